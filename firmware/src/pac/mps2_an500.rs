//! ARM MPS2 AN500 (Cortex-M7) as QEMU `mps2-an500` models it: CMSDK APB timers 0/1 on IRQ
//! 8/9, UART0 on IRQ 0/1; UART4's two vectors (20, 21) serve as RTIC dispatchers.

super::device!(3, 32, {
    UART0RX = 0,
    UART0TX = 1,
    TIMER0 = 8,
    TIMER1 = 9,
    DUALTIMER = 10,
    UART4RX = 20,
    UART4TX = 21,
});
