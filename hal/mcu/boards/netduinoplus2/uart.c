/* USART1 (PA9 TX, PA10 RX, alternate function 7), 115200 8N1, to the
 * bridge. QEMU's netduinoplus2 connects its first -serial to USART1.
 *
 * Received bytes come through the receive interrupt into a ring buffer:
 * the USART holds one byte, and a sender on a real line does not wait
 * for the core (at 115200 a byte takes 87 us, a learning control step
 * up to 0.75 ms). The interrupt is the only writer of the head, the
 * main loop the only writer of the tail, each a byte-sized store, so
 * neither needs the other masked (one core: a compiler barrier keeps the
 * byte's store before the head's, its load before the tail's). A byte with no room in the ring is
 * counted and dropped; so is an overrun. Either leaves a frame whose CRC
 * fails, which the receiver drops and the bridge sends again.
 * Transmission is polled: the firmware writes one answer per frame. */
#include "board.h"
#include "nd2.h"

#define UART_BAUD 115200u
#define RING_MASK (ND2_UART_RING - 1u)
#define NVIC_ISER ((volatile uint32_t *)0xE000E100u)
#define BARRIER() __asm__ volatile("" ::: "memory")

static struct {
    uint8_t buf[ND2_UART_RING];
    volatile uint8_t head; /* written by the interrupt */
    volatile uint8_t tail; /* written by board_uart_getc */
    uint32_t dropped, overruns;
} rx;

#if ND2_UART_RING != 256u
#error "head and tail are bytes: ND2_UART_RING must be 256"
#endif

void nd2_uart_init(uint32_t pclk_hz)
{
    struct nd2_rcc *rcc = ND2_RCC;
    struct nd2_gpio *pa = ND2_GPIOA;
    struct nd2_usart *u = ND2_USART1;
    ND2_WR(rcc->AHB1ENR, ND2_RD(rcc->AHB1ENR) | RCC_AHB1ENR_GPIOAEN);
    ND2_WR(rcc->APB2ENR, ND2_RD(rcc->APB2ENR) | RCC_APB2ENR_USART1EN);
    ND2_WR(pa->MODER, (ND2_RD(pa->MODER) & ~(0xFu << 18)) | (0xAu << 18)); /* PA9, PA10: AF */
    ND2_WR(pa->AFR[1], (ND2_RD(pa->AFR[1]) & ~0xFF0u) | 0x770u);          /* AF7: USART1 */
    rx.head = rx.tail = 0u;
    rx.dropped = rx.overruns = 0u;
    /* Oversampling by 16: BRR is PCLK / baud in 12.4 fixed point. */
    ND2_WR(u->BRR, (pclk_hz + UART_BAUD / 2u) / UART_BAUD);
    ND2_WR(u->CR1, USART_CR1_UE | USART_CR1_TE | USART_CR1_RE | USART_CR1_RXNEIE);
#ifndef ND2_FAKE_REGS
    NVIC_ISER[ND2_USART1_IRQ / 32u] = 1u << (ND2_USART1_IRQ % 32u);
#endif
}

/* RXNE or ORE: reading SR then DR takes the byte and clears both. */
void USART1_IRQHandler(void)
{
    struct nd2_usart *u = ND2_USART1;
    uint32_t sr = ND2_RD(u->SR);
    if (!(sr & (USART_SR_RXNE | USART_SR_ORE))) {
        return;
    }
    uint8_t b = (uint8_t)ND2_RD(u->DR);
    if (sr & USART_SR_ORE) {
        rx.overruns++;
    }
    uint8_t next = (uint8_t)(rx.head + 1u);
    if (next == rx.tail) {
        rx.dropped++;
        return;
    }
    rx.buf[rx.head] = b;
    BARRIER();
    rx.head = next;
}

int board_uart_getc(void)
{
    uint8_t t = rx.tail;
    if (t == rx.head) {
        return -1;
    }
    BARRIER();
    int b = rx.buf[t];
    BARRIER();
    rx.tail = (uint8_t)(t + 1u);
    return b;
}

void board_uart_putc(uint8_t byte)
{
    struct nd2_usart *u = ND2_USART1;
    while (!(ND2_RD(u->SR) & USART_SR_TXE)) {
    }
    ND2_WR(u->DR, byte);
}

uint32_t nd2_uart_dropped(void)
{
    return rx.dropped;
}

uint32_t nd2_uart_overruns(void)
{
    return rx.overruns;
}
