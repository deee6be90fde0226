// ubus:<channel> — the user-space virtual bus, the embedded default where the kernel has
// no CONFIG_CAN (docs/spec.md §3.2). Every process that opens the same channel maps the same ring
// (ring_layout.hpp) from $GREENWAVE_UBUS_DIR (default /dev/shm) as greenwave-ubus-<channel>.
//
// Discovery: there is none to do — the file IS the bus. Every open port holds a shared lock
// on it (a whole-file open-file-description lock, fcntl(2) F_OFD_SETLK). An opener that gets
// the exclusive lock instead is alone on the channel and (re)initialises the ring: a fresh
// file, or one left by a run whose processes have all gone (stale: never silently reused);
// its lock then turns shared atomically, so no other opener can find the file unlocked in
// between and initialise it again. Other openers map it and start reading at the
// current end (a node sees the frames published after it joined, as with vcan). A node that
// dies just stops reading; its cursor is private, so no one waits for it. A node killed
// while publishing leaves the robust mutex EOWNERDEAD and an unpublished slot, which the
// next writer recovers. Files are created 0600 and refused when another user owns them;
// ubus_remove() deletes one (greenwave run removes its channels at exit). No root is needed.
// (The file handling is shm_segment.hpp's, shared with the wake groups.)
//
// Wake group: a port opened with one (its name follows the channel-name rule) maps the
// group's file, ubus_path(<group>), by the same rules, and sleeps on and rings it as
// wake_group.hpp describes; ubus_remove(<group>) deletes it.
#pragma once

#include <memory>
#include <string>

#include "hal/can_port.hpp"

namespace gw::hal {

std::unique_ptr<CanPort> open_ubus_port(const std::string& channel, std::string& error);
// The same on wake group `wake_group` ("" = none).
std::unique_ptr<CanPort> open_ubus_port(const std::string& channel, const std::string& wake_group, std::string& error);
// Path of a channel's (or wake group's) segment; "" if the channel name is invalid (allowed: [A-Za-z0-9_.-]{1,64}).
std::string ubus_path(const std::string& channel);
bool ubus_remove(const std::string& channel);
// How many ports have ever opened the channel since its ring was (re)initialised, live or
// closed (the ring's node-uid counter); -1 if the channel has no file or no initialised ring.
// A ring its creator has just opened reads 1, and 2 once a second port has joined.
long ubus_ports_opened(const std::string& channel);

}  // namespace gw::hal
