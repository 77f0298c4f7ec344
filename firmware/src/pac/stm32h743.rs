//! STM32H743 (RM0433 vector table positions) for the hypothetical board: IMU data-ready on
//! EXTI0, control timer TIM6, step timer TIM2, telemetry USART3; UART4/UART5 as dispatchers.

super::device!(4, 150, {
    EXTI0 = 6,
    TIM2 = 28,
    SPI1 = 35,
    SPI2 = 36,
    USART3 = 39,
    UART4 = 52,
    UART5 = 53,
    TIM6_DAC = 54,
});
