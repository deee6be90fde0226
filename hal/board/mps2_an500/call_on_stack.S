/* gw_call_on_stack(body, arg, stack_top): runs body(arg) in thread mode on the process stack
 * pointer set to stack_top (CONTROL.SPSEL = 1, Armv7-M B1.4.4), then returns on the main
 * stack. Interrupts taken meanwhile use the main stack, as under an RTOS. */
  .syntax unified
  .thumb
  .section .text.gw_call_on_stack, "ax", %progbits
  .global gw_call_on_stack
  .type gw_call_on_stack, %function
gw_call_on_stack:
  push {r4, r5, r6, lr}
  mrs r4, control
  mrs r5, psp
  msr psp, r2
  orr r3, r4, #2
  msr control, r3
  isb
  mov r3, r0
  mov r0, r1
  blx r3
  mrs r3, control
  bic r3, r3, #2
  msr control, r3
  isb
  msr psp, r5
  pop {r4, r5, r6, pc}
  .size gw_call_on_stack, . - gw_call_on_stack
