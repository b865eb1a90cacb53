/* netduinoplus2 (STM32F405RG): the peripheral registers the board files
 * use, as structs at their base addresses, and the board's own calls.
 *
 * Every access to RCC, FLASH, IWDG and USART registers (and to the flash
 * memory being programmed) goes through ND2_RD/ND2_WR. In the image they
 * are plain volatile accesses; a host test built with -DND2_FAKE_REGS
 * points the bases at structs of its own and routes the accesses through
 * nd2_fake_read/nd2_fake_write, so a fake can act on a write (a key
 * sequence, a start bit) as the peripheral does. The .c files are the
 * same ones the image links. */
#ifndef ND2_H
#define ND2_H

#include <stddef.h>
#include <stdint.h>

typedef volatile uint32_t nd2_reg;

struct nd2_rcc {
    nd2_reg CR, PLLCFGR, CFGR, CIR, AHB1RSTR, AHB2RSTR, AHB3RSTR, r0;
    nd2_reg APB1RSTR, APB2RSTR, r1[2], AHB1ENR, AHB2ENR, AHB3ENR, r2;
    nd2_reg APB1ENR, APB2ENR, r3[2], AHB1LPENR, AHB2LPENR, AHB3LPENR, r4;
    nd2_reg APB1LPENR, APB2LPENR, r5[2], BDCR, CSR;
};

struct nd2_flash {
    nd2_reg ACR, KEYR, OPTKEYR, SR, CR, OPTCR;
};

struct nd2_iwdg {
    nd2_reg KR, PR, RLR, SR;
};

struct nd2_usart {
    nd2_reg SR, DR, BRR, CR1, CR2, CR3, GTPR;
};

struct nd2_gpio {
    nd2_reg MODER, OTYPER, OSPEEDR, PUPDR, IDR, ODR, BSRR, LCKR, AFR[2];
};

#ifdef ND2_FAKE_REGS
extern struct nd2_rcc nd2_fake_rcc;
extern struct nd2_flash nd2_fake_flash;
extern struct nd2_iwdg nd2_fake_iwdg;
extern struct nd2_usart nd2_fake_usart;
extern struct nd2_gpio nd2_fake_gpio;
extern uint32_t nd2_fake_params[];
uint32_t nd2_fake_read(const nd2_reg *reg);
void nd2_fake_write(nd2_reg *reg, uint32_t v);
#define ND2_RCC (&nd2_fake_rcc)
#define ND2_FLASH (&nd2_fake_flash)
#define ND2_IWDG (&nd2_fake_iwdg)
#define ND2_USART1 (&nd2_fake_usart)
#define ND2_GPIOA (&nd2_fake_gpio)
#define ND2_PARAMS_BASE ((nd2_reg *)nd2_fake_params)
#define ND2_RD(r) nd2_fake_read(&(r))
#define ND2_WR(r, v) nd2_fake_write(&(r), (v))
#else
#define ND2_RCC ((struct nd2_rcc *)0x40023800u)
#define ND2_FLASH ((struct nd2_flash *)0x40023C00u)
#define ND2_IWDG ((struct nd2_iwdg *)0x40003000u)
#define ND2_USART1 ((struct nd2_usart *)0x40011000u)
#define ND2_GPIOA ((struct nd2_gpio *)0x40020000u)
#define ND2_PARAMS_BASE ((nd2_reg *)0x080C0000u) /* flash sector 10 */
#define ND2_RD(r) (r)
#define ND2_WR(r, v) ((r) = (v))
#endif

/* ---- clocks (rcc.c) ---- */

#define ND2_HSI_HZ 16000000u
/* The crystal on HSE: the Netduino Plus 2 has 25 MHz; another board
 * builds with -DND2_HSE_HZ=its own (a whole number of MHz). */
#ifndef ND2_HSE_HZ
#define ND2_HSE_HZ 25000000u
#endif
#define ND2_PLL_HZ 168000000u

#define RCC_CR_HSION (1u << 0)
#define RCC_CR_HSIRDY (1u << 1)
#define RCC_CR_HSEON (1u << 16)
#define RCC_CR_HSERDY (1u << 17)
#define RCC_CR_PLLON (1u << 24)
#define RCC_CR_PLLRDY (1u << 25)
#define RCC_PLLCFGR_SRC_HSE (1u << 22)
#define RCC_CFGR_SW_MASK 0x3u
#define RCC_CFGR_SW_HSI 0x0u
#define RCC_CFGR_SW_PLL 0x2u
#define RCC_CFGR_SWS_MASK (0x3u << 2)
#define RCC_CFGR_SWS_PLL (0x2u << 2)
#define RCC_CFGR_PPRE1_DIV4 (0x5u << 10)
#define RCC_CFGR_PPRE2_DIV2 (0x4u << 13)
#define RCC_CSR_RMVF (1u << 24)
#define RCC_CSR_BORRSTF (1u << 25)
#define RCC_CSR_PINRSTF (1u << 26)
#define RCC_CSR_PORRSTF (1u << 27)
#define RCC_CSR_SFTRSTF (1u << 28)
#define RCC_CSR_IWDGRSTF (1u << 29)
#define RCC_CSR_WWDGRSTF (1u << 30)
#define RCC_CSR_LPWRRSTF (1u << 31)
#define RCC_CSR_FLAGS 0xFE000000u
#define RCC_AHB1ENR_GPIOAEN (1u << 0)
#define RCC_APB2ENR_USART1EN (1u << 4)

#define FLASH_ACR_LATENCY_MASK 0xFu
#define FLASH_ACR_PRFTEN (1u << 8)
#define FLASH_ACR_ICEN (1u << 9)
#define FLASH_ACR_DCEN (1u << 10)
#define FLASH_ACR_DCRST (1u << 12)
#define ND2_PLL_WAIT_STATES 5u /* 168 MHz at 2.7-3.6 V (RM0090 table 10) */

/* Polls of a ready flag before giving up on it (a stuck oscillator, or
 * an emulator whose RCC reads 0): far longer than the datasheet's
 * start-up times (HSE 2 ms, PLL lock 0.3 ms) at 16 MHz. */
#define ND2_RCC_POLLS 100000u

/* What the clock setup ended with. */
enum nd2_clock_source {
    ND2_CLOCK_PLL = 0,         /* HSE + PLL, 168 MHz, 5 wait states */
    ND2_CLOCK_HSI_NO_HSE,      /* HSE never ready: 16 MHz HSI */
    ND2_CLOCK_HSI_NO_PLL,      /* the PLL never locked: HSI, HSE off again */
    ND2_CLOCK_HSI_NO_LATENCY,  /* the wait states did not read back: HSI */
    ND2_CLOCK_HSI_NO_SWITCH,   /* SWS never said PLL: HSI */
};

struct nd2_clocks {
    uint32_t core_hz;   /* HCLK: the core and SysTick */
    uint32_t apb2_hz;   /* PCLK2: USART1 */
    uint8_t source;     /* enum nd2_clock_source */
};

/* HSE + PLL to 168 MHz (APB1 /4, APB2 /2) with 5 flash wait states;
 * every wait bounded; on any failure back to HSI at 0 wait states, which
 * the result records. */
void nd2_clock_init(void);

/* The setup's result (after nd2_clock_init, which board_init calls). */
const struct nd2_clocks *nd2_clocks(void);

/* Why the board started, from RCC_CSR (its flags cleared afterwards);
 * where the register reads 0 (QEMU's stub) from a word in .noinit as
 * on mps2-an386. */
void nd2_reset_cause_init(void);

/* ---- SysTick (tick.c) ---- */
void nd2_tick_init(uint32_t hz);

/* The rate SysTick counts at: the core clock on the real part; QEMU's
 * netduinoplus2 runs SysTick at its fixed 168 MHz whatever RCC says
 * (qemu.c, chip.c). */
uint32_t nd2_systick_hz(void);

/* ---- USART1 (uart.c) ---- */

#define USART_SR_ORE (1u << 3)
#define USART_SR_RXNE (1u << 5)
#define USART_SR_TC (1u << 6)
#define USART_SR_TXE (1u << 7)
#define USART_CR1_RE (1u << 2)
#define USART_CR1_TE (1u << 3)
#define USART_CR1_RXNEIE (1u << 5)
#define USART_CR1_UE (1u << 13)
#define ND2_USART1_IRQ 37u
#define ND2_UART_RING 256u /* a power of 2; two of the largest frames */

void nd2_uart_init(uint32_t pclk_hz);
void USART1_IRQHandler(void);

/* Bytes the receive interrupt had no room for, and overruns (a byte lost
 * in the USART because the interrupt came late). */
uint32_t nd2_uart_dropped(void);
uint32_t nd2_uart_overruns(void);

/* ---- the flash controller (flash.c, the real part's image) ---- */

#define FLASH_KEY1 0x45670123u
#define FLASH_KEY2 0xCDEF89ABu
#define FLASH_SR_EOP (1u << 0)
#define FLASH_SR_OPERR (1u << 1)
#define FLASH_SR_WRPERR (1u << 4)
#define FLASH_SR_PGAERR (1u << 5)
#define FLASH_SR_PGPERR (1u << 6)
#define FLASH_SR_PGSERR (1u << 7)
#define FLASH_SR_BSY (1u << 16)
#define FLASH_SR_ERRORS (FLASH_SR_OPERR | FLASH_SR_WRPERR | FLASH_SR_PGAERR | \
                         FLASH_SR_PGPERR | FLASH_SR_PGSERR)
#define FLASH_CR_PG (1u << 0)
#define FLASH_CR_SER (1u << 1)
#define FLASH_CR_SNB_SHIFT 3u
#define FLASH_CR_SNB_MASK (0xFu << 3)
#define FLASH_CR_PSIZE_X32 (0x2u << 8) /* 2.7-3.6 V: word parallelism */
#define FLASH_CR_STRT (1u << 16)
#define FLASH_CR_LOCK (1u << 31)

/* The parameter slots: sectors 10 and 11, 128 KiB each, after the image
 * (the linker script keeps the image below them). */
#define ND2_PARAMS_SECTOR 10u
#define ND2_SECTOR_BYTES (128u * 1024u)

/* Polls of BSY before an operation is given up as IT2_E_TIMEOUT: a
 * 128 KiB sector erase takes up to 2 s at x32 (datasheet t_ERASE128KB),
 * a word 100 us; each poll takes several cycles at 168 MHz. */
#define ND2_FLASH_ERASE_POLLS 200000000u
#define ND2_FLASH_WORD_POLLS 100000u

/* The watchdog during a sector erase: longer than the erase (the core
 * stalls on every flash fetch while it runs, so nothing kicks it). */
#define ND2_ERASE_WATCHDOG_MS 4000u

int nd2_flash_unlock(void);
void nd2_flash_lock(void);
int nd2_flash_erase_sector(unsigned sector);
int nd2_flash_program_words(nd2_reg *dst, const uint32_t *src, size_t n);

/* ---- the independent watchdog (iwdg.c) ---- */

#define IWDG_KEY_RELOAD 0xAAAAu
#define IWDG_KEY_ACCESS 0x5555u
#define IWDG_KEY_START 0xCCCCu
#define IWDG_SR_PVU (1u << 0)
#define IWDG_SR_RVU (1u << 1)
#define IWDG_RLR_MAX 0xFFFu
#define ND2_LSI_HZ 32000u /* nominal; 17 to 47 kHz on the part */
#define ND2_IWDG_POLLS 100000u

/* Set the running watchdog's period (the flash driver lengthens it for
 * a sector erase); IT2_E_TIMEOUT when the update flags never cleared. */
int nd2_iwdg_set_timeout(uint32_t timeout_ms);

/* The period board_watchdog_start asked for (0: not started). */
uint32_t nd2_iwdg_timeout(void);

#endif /* ND2_H */
