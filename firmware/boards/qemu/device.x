PROVIDE(UART0RX = DefaultHandler);
PROVIDE(UART0TX = DefaultHandler);
PROVIDE(TIMER0 = DefaultHandler);
PROVIDE(TIMER1 = DefaultHandler);
PROVIDE(DUALTIMER = DefaultHandler);
PROVIDE(UART4RX = DefaultHandler);
PROVIDE(UART4TX = DefaultHandler);
