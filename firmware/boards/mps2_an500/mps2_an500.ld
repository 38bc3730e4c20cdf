/* Memory map of the firmware image on QEMU's mps2-an500 (Arm MPS2 board, AN500 FPGA image,
 * Cortex-M7), cut down to the budget of the microcontroller the firmware is written for:
 * 512 KiB of flash and 128 KiB of RAM. The link fails when the firmware does not fit.
 *   FLASH   0x00000000  ZBT SSRAM1 on the board, where the vector table must be; read-only here
 *   RAM     0x20000000  ZBT SSRAM2/3: .data, .bss, the stack
 *   EXTMEM  0x60000000  the board's 16 MiB PSRAM: what a real board keeps outside the MCU
 *                       (the non-volatile store, a QSPI flash there) and, in the test image,
 *                       the fake devices the tests drive; not counted against the budget
 */
MEMORY
{
  FLASH  (rx)  : ORIGIN = 0x00000000, LENGTH = 512K
  RAM    (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
  EXTMEM (rw)  : ORIGIN = 0x60000000, LENGTH = 16M
}

/* Stack at the top of RAM; the link fails unless this much is left above .bss. */
__stack_size = DEFINED(__stack_size) ? __stack_size : 16K;

ENTRY(Reset_Handler)

SECTIONS
{
  .text :
  {
    KEEP(*(.vectors))
    *(.text .text.*)
    *(.rodata .rodata.*)
    . = ALIGN(4);
    __preinit_array_start = .;
    KEEP(*(.preinit_array))
    __preinit_array_end = .;
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
    . = ALIGN(4);
  } > FLASH

  .ARM.exidx :
  {
    *(.ARM.exidx* .gnu.linkonce.armexidx.*)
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
    *(.bss .bss.* COMMON)
    . = ALIGN(8);
    __bss_end = .;
  } > RAM

  /* Outside the MCU: zeroed at reset like .bss. */
  .extmem (NOLOAD) : ALIGN(8)
  {
    __extmem_start = .;
    *(.extmem .extmem.*)
    . = ALIGN(8);
    __extmem_end = .;
  } > EXTMEM

  __stack_top = ORIGIN(RAM) + LENGTH(RAM);
  ASSERT(__bss_end + __stack_size <= __stack_top, "the firmware's RAM and stack do not fit 128 KiB")

  /* newlib's sbrk would place a heap after .bss: the firmware has none, so there is no room. */
  end = __bss_end;
  _end = end;

  .ARM.attributes 0 : { *(.ARM.attributes) }
}
