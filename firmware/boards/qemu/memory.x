/* QEMU mps2-an500: ZBT SSRAM1 (code, loaded by -kernel) and ZBT SSRAM2/3 (data). */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   : ORIGIN = 0x20000000, LENGTH = 4M
}
