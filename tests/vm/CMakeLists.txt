# Real SocketCAN tests. The kernel here (and in CI) has no CAN, so each runs inside a small VM
# with Debian's stock kernel (tools/vm/run_in_vm.sh); on a host with vcan they could run
# natively. Exit code 3 from the runner (no qemu/kernel) marks the test skipped.
set(GW_VM ${PROJECT_SOURCE_DIR}/tools/vm/run_in_vm.sh)

add_test(NAME vm.socketcan_backend_live
  COMMAND ${GW_VM} --timeout 600 -- /bin/sh ${CMAKE_CURRENT_SOURCE_DIR}/socketcan_live.sh $<TARGET_FILE:hal_socketcan_test>)
add_test(NAME vm.candump_interop
  COMMAND ${GW_VM} --timeout 600 --out ${CMAKE_CURRENT_BINARY_DIR}/candump_interop -- /bin/sh
          ${CMAKE_CURRENT_SOURCE_DIR}/candump_interop.sh $<TARGET_FILE:greenwave-trace>
          ${CMAKE_CURRENT_SOURCE_DIR}/reference.log ${CMAKE_CURRENT_BINARY_DIR}/candump_interop)
add_test(NAME vm.isotp_kernel_interop
  COMMAND ${GW_VM} --timeout 600 --out ${CMAKE_CURRENT_BINARY_DIR}/isotp_interop -- /bin/sh
          ${CMAKE_CURRENT_SOURCE_DIR}/isotp_interop.sh $<TARGET_FILE:greenwave-isotp> ${CMAKE_CURRENT_BINARY_DIR}/isotp_interop)
add_test(NAME vm.bus_run_vcan
  COMMAND ${GW_VM} --timeout 1200 --out ${CMAKE_CURRENT_BINARY_DIR}/bus_run_vcan -- /bin/sh
          ${CMAKE_CURRENT_SOURCE_DIR}/bus_run_vcan.sh $<TARGET_FILE:greenwave> $<TARGET_FILE:greenwave-ecu>
          ${CMAKE_CURRENT_SOURCE_DIR}/vcan_short.toml ${CMAKE_CURRENT_BINARY_DIR}/bus_run_vcan)
set_tests_properties(vm.socketcan_backend_live vm.candump_interop vm.isotp_kernel_interop vm.bus_run_vcan PROPERTIES
  LABELS vm SKIP_RETURN_CODE 3 TIMEOUT 900 RESOURCE_LOCK vm)
# The full vcan bus run takes ≈ 700 s under TCG emulation on a loaded 2-core machine.
set_tests_properties(vm.bus_run_vcan PROPERTIES TIMEOUT 1300)
# CAN FD on an FD-capable vcan (MTU 72): the backend against candump / canplayer, and ISO-TP
# over CAN FD against the kernel's can-isotp in CAN FD mode.
add_test(NAME vm.canfd_candump_interop
  COMMAND ${GW_VM} --timeout 600 --out ${CMAKE_CURRENT_BINARY_DIR}/canfd_candump_interop -- /bin/sh
          ${CMAKE_CURRENT_SOURCE_DIR}/canfd_candump_interop.sh $<TARGET_FILE:greenwave-trace>
          ${CMAKE_CURRENT_SOURCE_DIR}/reference_fd.log ${CMAKE_CURRENT_BINARY_DIR}/canfd_candump_interop)
add_test(NAME vm.isotp_fd_kernel_interop
  COMMAND ${GW_VM} --timeout 600 --out ${CMAKE_CURRENT_BINARY_DIR}/isotp_fd_interop -- /bin/sh
          ${CMAKE_CURRENT_SOURCE_DIR}/isotp_fd_interop.sh $<TARGET_FILE:greenwave-isotp> ${CMAKE_CURRENT_BINARY_DIR}/isotp_fd_interop)
set_tests_properties(vm.canfd_candump_interop vm.isotp_fd_kernel_interop PROPERTIES
  LABELS vm SKIP_RETURN_CODE 3 TIMEOUT 900 RESOURCE_LOCK vm)
# SecOC attack tests on real SocketCAN: the platoon run and the attacker on vcan1..vcan5, the
# four attacks of tests/secoc (the forged beacon sender as there: vehicle 5's own key, on the
# channels of vehicles 2..4). The attacker is paced in bus time, every 2nd Run tick (5 forged
# SPaT per genuine one at 10 Hz), not every tick as on ubus: its frames per simulated second are
# then the same whatever the emulation's speed, and few enough that under TCG with ASan the 5 ECU
# processes keep within the lockstep's 10 s tick deadline.
foreach(_atk forge-spat replay-spat forge-beacon flood)
  set(_channels)
  if(_atk STREQUAL "replay-spat")
    set(_extra --record-pairs 20 --every-ticks 2)
  elseif(_atk STREQUAL "forge-beacon")
    set(_channels --channels 2,3,4)
    set(_extra --key-file ${PROJECT_SOURCE_DIR}/tests/secoc/secoc_short.keys --sign-as ecu05 --every-ticks 2)
  else()
    set(_extra --every-ticks 2)
  endif()
  add_test(NAME vm.secoc_attack_${_atk}_vcan
    COMMAND ${GW_VM} --timeout 800 --out ${CMAKE_CURRENT_BINARY_DIR}/secoc_attack_${_atk} -- /bin/sh
            ${CMAKE_CURRENT_SOURCE_DIR}/secoc_attack_vcan.sh $<TARGET_FILE:greenwave> $<TARGET_FILE:greenwave-attack>
            ${CMAKE_CURRENT_SOURCE_DIR}/vcan_secoc.toml ${_atk} ${CMAKE_CURRENT_BINARY_DIR}/secoc_attack_${_atk}
            ${_channels} -- ${_extra})
  set_tests_properties(vm.secoc_attack_${_atk}_vcan PROPERTIES LABELS "vm;secoc" SKIP_RETURN_CODE 3 TIMEOUT 900 RESOURCE_LOCK vm)
endforeach()
# SLCAN against the Linux slcan driver: slcand on one pty of a pair, greenwave-trace's slcan:
# on the other, cansend -> record and replay -> candump (tests/slcan/pty_relay.py joins them).
add_test(NAME vm.slcan_kernel_interop
  COMMAND ${GW_VM} --timeout 600 --out ${CMAKE_CURRENT_BINARY_DIR}/slcan_kernel_interop -- /bin/sh
          ${CMAKE_CURRENT_SOURCE_DIR}/slcan_kernel_interop.sh $<TARGET_FILE:greenwave-trace>
          ${CMAKE_CURRENT_SOURCE_DIR}/slcan_reference.log ${CMAKE_CURRENT_BINARY_DIR}/slcan_kernel_interop)
set_tests_properties(vm.slcan_kernel_interop PROPERTIES LABELS "vm;slcan" SKIP_RETURN_CODE 3 TIMEOUT 900 RESOURCE_LOCK vm)
# The runner's accelerator: KVM only where it runs a guest, else TCG with a notice. The probe
# cases need no VM; the boot case acts out a KVM whose guest hangs before init.
add_test(NAME vm.accel_probe COMMAND /bin/sh ${CMAKE_CURRENT_SOURCE_DIR}/accel_fallback.sh probe)
add_test(NAME vm.accel_kvm_boot_fallback COMMAND /bin/sh ${CMAKE_CURRENT_SOURCE_DIR}/accel_fallback.sh boot)
set_tests_properties(vm.accel_probe PROPERTIES LABELS vm TIMEOUT 120)
set_tests_properties(vm.accel_kvm_boot_fallback PROPERTIES LABELS vm SKIP_RETURN_CODE 3 TIMEOUT 600 RESOURCE_LOCK vm)
