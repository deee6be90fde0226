/* Reset entry of the ECU image (Armv7-M): main stack, FPU access, .data copied from flash,
 * .bss zeroed, then gw_board_start (vectors.cpp: static constructors, the image's main).
 * Written in assembly so that no compiler-generated code runs before the FPU is enabled
 * (CPACR, Armv7-M Architecture Reference Manual B3.2.20) or before .data/.bss exist. */
  .syntax unified
  .thumb
  .section .text.gw_reset_handler, "ax", %progbits
  .global gw_reset_handler
  .type gw_reset_handler, %function
gw_reset_handler:
  ldr r0, =__main_stack_top
  msr msp, r0
  ldr r0, =0xE000ED88          /* CPACR: CP10 and CP11 full access */
  ldr r1, [r0]
  orr r1, r1, #(0xF << 20)
  str r1, [r0]
  dsb
  isb
  ldr r0, =__data_start
  ldr r1, =__data_end
  ldr r2, =__data_load
1:
  cmp r0, r1
  bhs 2f
  ldr r3, [r2], #4
  str r3, [r0], #4
  b 1b
2:
  ldr r0, =__bss_start
  ldr r1, =__bss_end
  movs r3, #0
3:
  cmp r0, r1
  bhs 4f
  str r3, [r0], #4
  b 3b
4:
  bl gw_board_start
5:
  b 5b
  .size gw_reset_handler, . - gw_reset_handler
  .pool
