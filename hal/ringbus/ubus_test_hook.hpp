// For tests only: a function open_ubus_port() calls in the opener that initialises a channel,
// after the ring is initialised and before its exclusive lock becomes the shared one. A hook
// that sleeps holds every other opener of that channel at the lock for that long (they must
// not initialise the ring again); one that counts tells how many openers initialised it.
// Set before fork() to reach child processes. nullptr (the default): no call.
#pragma once

namespace gw::hal::ubus_test {

void set_before_downgrade_hook(void (*hook)());

}  // namespace gw::hal::ubus_test
