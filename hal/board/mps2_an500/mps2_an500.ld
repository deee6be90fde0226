/* Memory map of the ECU image on an Arm MPS2 board with the AN500 FPGA image (Cortex-M7),
 * as QEMU's mps2-an500 machine models it (hw/arm/mps2.c; Arm AN500 application note):
 * ZBT SSRAM1 at 0x00000000 holds the code (the "flash": the vector table is fetched from
 * address 0 at reset), ZBT SSRAM2/3 at 0x20000000 the data. The regions are the ECU's budget,
 * not the board's size: 2 MiB of flash, 1 MiB of RAM. Everything the image writes — .data,
 * .bss (the EcuNode, every task stack, the crypto pool) and the main stack — is in RAM, so an
 * image that does not fit fails to link ("region `RAM' overflowed"). There is no heap: no
 * heap section, no `end` symbol and no _sbrk, so anything that pulls in malloc fails to link.
 * CALIB is the calibration sector (firmware/ecu_node/calibration_image.hpp), flashed
 * separately from the code (QEMU: -device loader,file=CAL,addr=0x00200000). */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 2M
  CALIB (r)   : ORIGIN = 0x00200000, LENGTH = 4K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 1M
}

/* The main stack (reset, interrupts, the idle loop); the tasks run on their own stacks. */
__main_stack_size = 8K;

/* The calibration sector: symbols only, no section, so the ELF loads nothing there. */
__calibration_start = ORIGIN(CALIB);
__calibration_end = ORIGIN(CALIB) + LENGTH(CALIB);

ENTRY(gw_reset_handler)

SECTIONS
{
  .isr_vector : ALIGN(4)
  {
    KEEP(*(.isr_vector))
  } > FLASH

  .text : ALIGN(4)
  {
    *(.text .text.*)
    *(.rodata .rodata.*)
    KEEP(*(.init))
    KEEP(*(.fini))
    . = ALIGN(4);
  } > FLASH

  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
  .ARM.exidx : { __exidx_start = .; *(.ARM.exidx* .gnu.linkonce.armexidx.*) __exidx_end = .; } > FLASH

  .init_array : ALIGN(4)
  {
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
  } > FLASH

  .data : ALIGN(8)
  {
    __data_start = .;
    *(.data .data.*)
    . = ALIGN(8);
    __data_end = .;
  } > RAM AT > FLASH
  __data_load = LOADADDR(.data);

  .bss (NOLOAD) : ALIGN(8)
  {
    __bss_start = .;
    *(.bss .bss.*)
    *(COMMON)
    . = ALIGN(8);
    __bss_end = .;
  } > RAM

  .main_stack (NOLOAD) : ALIGN(8)
  {
    __main_stack_limit = .;
    . = . + __main_stack_size;
    __main_stack_top = .;
  } > RAM

  /DISCARD/ : { *(.note.GNU-stack) *(.gnu_debuglink) }
}
