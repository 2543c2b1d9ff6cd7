/*
 * simavr harness for the cotton rover firmware images (ATmega2560 @ 16 MHz).
 *
 * Loads an .elf, wires UART0 to a pseudo-terminal and takes line commands on stdin to drive input
 * pins and read outputs.  Prints "pty <path>" then "ready" on stdout.
 *
 *   simavr_harness [-l LINK] [-f] [-m MCU] firmware.elf
 *     -l LINK  also create symlink LINK -> pty slave (removed on exit)
 *     -f       free-running (no real-time throttle; default: simulated time tracks wall time)
 *
 * stdin commands (one reply line each, on stdout):
 *   pin C5 1             drive input pin PC5 high        -> "ok"
 *   adc 0 2500           ADC channel 0 = 2500 mV (AVCC 5000 mV) -> "ok"
 *   quad E4 E5 400 2000  400 quadrature edges (A=PE4, B=PE5; negative = reverse) at 2000 edges/s
 *   get A0               level of pin PA0            -> "pin A0 1"
 *   port A               port A registers            -> "port A ddr=ff port=00 pin=00"
 *   count A4             rising edges seen on PA4    -> "count A4 1234"
 *   ocr1                 Timer1 compare registers    -> "ocr1 a=3000 b=3000 icr=39999 a_us=1500 b_us=1500"
 *   time                 simulated time              -> "time 123456" (microseconds)
 *   quit
 */
#define _GNU_SOURCE
#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <pty.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/select.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include <simavr/avr_adc.h>
#include <simavr/avr_ioport.h>
#include <simavr/avr_uart.h>
#include <simavr/sim_avr.h>
#include <simavr/sim_elf.h>
#include <simavr/sim_irq.h>

#define F_CPU_HZ 16000000UL
#define NPORTS 11
static const char kPorts[NPORTS] = {'A', 'B', 'C', 'D', 'E', 'F', 'G', 'H', 'J', 'K', 'L'};

static avr_t *g_avr;
static int g_master = -1;
static int g_uart_xon = 1;
static uint8_t g_rx[4096];
static size_t g_rx_len;
static unsigned long g_rising[NPORTS][8];
static uint8_t g_level[NPORTS][8];
static char g_link[512];
static volatile sig_atomic_t g_stop;
/* Externally driven input levels (-1 = not driven).  Re-applied whenever the firmware's own port
 * writes (e.g. enabling a pull-up) changed them: an external driver is stronger than a pull-up. */
static int8_t g_driven[NPORTS][8];

/* Quadrature generator state (one at a time is enough for tests; a new command replaces it). */
static struct {
  avr_irq_t *a, *b;
  int pa, ba, pb, bb; /* port index / bit of A and B */
  long remaining; /* signed edges left */
  int state;      /* 0..3 gray index */
  avr_cycle_count_t period;
} g_quad;

static int portIndex(char c) {
  for (int i = 0; i < NPORTS; ++i)
    if (kPorts[i] == toupper((unsigned char)c)) return i;
  return -1;
}

static avr_irq_t *pinIrq(const char *spec) {
  if (strlen(spec) != 2 || portIndex(spec[0]) < 0 || spec[1] < '0' || spec[1] > '7') return NULL;
  return avr_io_getirq(g_avr, AVR_IOCTL_IOPORT_GETIRQ(toupper((unsigned char)spec[0])), spec[1] - '0');
}

static void onUartOut(struct avr_irq_t *irq, uint32_t value, void *param) {
  (void)irq; (void)param;
  uint8_t b = (uint8_t)value;
  if (g_master >= 0) (void)!write(g_master, &b, 1); /* non-blocking; drop if nobody reads */
}
static void onXon(struct avr_irq_t *irq, uint32_t value, void *param) { (void)irq; (void)value; (void)param; g_uart_xon = 1; }
static void onXoff(struct avr_irq_t *irq, uint32_t value, void *param) { (void)irq; (void)value; (void)param; g_uart_xon = 0; }

static void onPin(struct avr_irq_t *irq, uint32_t value, void *param) {
  (void)irq;
  const int code = (int)(intptr_t)param;
  const int p = code / 8, bit = code % 8;
  if (value && !g_level[p][bit]) g_rising[p][bit]++;
  g_level[p][bit] = value ? 1 : 0;
}

static avr_cycle_count_t quadTick(struct avr_t *avr, avr_cycle_count_t when, void *param) {
  (void)avr; (void)param;
  static const uint8_t kGray[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}}; /* A leads B */
  if (g_quad.remaining == 0) return 0;
  if (g_quad.remaining > 0) { g_quad.state = (g_quad.state + 1) & 3; g_quad.remaining--; }
  else { g_quad.state = (g_quad.state + 3) & 3; g_quad.remaining++; }
  g_driven[g_quad.pa][g_quad.ba] = (int8_t)kGray[g_quad.state][0];
  g_driven[g_quad.pb][g_quad.bb] = (int8_t)kGray[g_quad.state][1];
  avr_raise_irq(g_quad.a, kGray[g_quad.state][0]);
  avr_raise_irq(g_quad.b, kGray[g_quad.state][1]);
  return g_quad.remaining != 0 ? when + g_quad.period : 0;
}

/* Current level of an input pin (PIN register). */
static int pinLevel(int p, int bit) {
  avr_ioport_state_t st;
  if (avr_ioctl(g_avr, AVR_IOCTL_IOPORT_GETSTATE(kPorts[p]), &st)) return 0;
  return (st.pin >> bit) & 1;
}

static void enforceDriven(void) {
  for (int p = 0; p < NPORTS; ++p) {
    avr_ioport_state_t st;
    int any = 0;
    for (int b = 0; b < 8; ++b) any |= g_driven[p][b] >= 0;
    if (!any || avr_ioctl(g_avr, AVR_IOCTL_IOPORT_GETSTATE(kPorts[p]), &st)) continue;
    for (int b = 0; b < 8; ++b) {
      if (g_driven[p][b] < 0 || ((st.ddr >> b) & 1)) continue;
      if ((int)((st.pin >> b) & 1) != g_driven[p][b])
        avr_raise_irq(avr_io_getirq(g_avr, AVR_IOCTL_IOPORT_GETIRQ(kPorts[p]), b), (uint32_t)g_driven[p][b]);
    }
  }
}

static void reply(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static void reply(const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  vprintf(fmt, ap);
  va_end(ap);
  putchar('\n');
  fflush(stdout);
}

static void command(char *line) {
  char cmd[16] = {0}, a1[16] = {0}, a2[16] = {0};
  long n1 = 0, n2 = 0;
  const int n = sscanf(line, "%15s %15s %15s %ld %ld", cmd, a1, a2, &n1, &n2);
  if (n <= 0) return;
  if (!strcmp(cmd, "pin") && n >= 3) {
    avr_irq_t *irq = pinIrq(a1);
    if (!irq) { reply("error bad pin %s", a1); return; }
    g_driven[portIndex(a1[0])][a1[1] - '0'] = (int8_t)(atoi(a2) ? 1 : 0);
    avr_raise_irq(irq, atoi(a2) ? 1 : 0);
    reply("ok");
  } else if (!strcmp(cmd, "adc") && n >= 3) {
    avr_raise_irq(avr_io_getirq(g_avr, AVR_IOCTL_ADC_GETIRQ, ADC_IRQ_ADC0 + atoi(a1)), (uint32_t)atol(a2));
    reply("ok");
  } else if (!strcmp(cmd, "quad") && n >= 5) {
    g_quad.a = pinIrq(a1);
    g_quad.b = pinIrq(a2);
    if (!g_quad.a || !g_quad.b || n2 <= 0) { reply("error bad quad"); return; }
    g_quad.pa = portIndex(a1[0]);
    g_quad.ba = a1[1] - '0';
    g_quad.pb = portIndex(a2[0]);
    g_quad.bb = a2[1] - '0';
    /* Start from the levels the pins have now (pull-ups read 1,1). */
    {
      int la = pinLevel(g_quad.pa, g_quad.ba), lb = pinLevel(g_quad.pb, g_quad.bb);
      g_quad.state = la ? (lb ? 2 : 1) : (lb ? 3 : 0);
    }
    g_quad.remaining = n1;
    g_quad.period = F_CPU_HZ / (unsigned long)n2;
    avr_cycle_timer_register(g_avr, g_quad.period, quadTick, NULL);
    reply("ok");
  } else if (!strcmp(cmd, "get") && n >= 2) {
    const int p = portIndex(a1[0]);
    avr_ioport_state_t st;
    if (p < 0 || strlen(a1) != 2 || avr_ioctl(g_avr, AVR_IOCTL_IOPORT_GETSTATE(kPorts[p]), &st)) {
      reply("error bad pin %s", a1);
      return;
    }
    const int bit = a1[1] - '0';
    const int level = ((st.ddr >> bit) & 1) ? (st.port >> bit) & 1 : (st.pin >> bit) & 1;
    reply("pin %c%d %d", kPorts[p], bit, level);
  } else if (!strcmp(cmd, "port") && n >= 2) {
    const int p = portIndex(a1[0]);
    avr_ioport_state_t st;
    if (p < 0 || avr_ioctl(g_avr, AVR_IOCTL_IOPORT_GETSTATE(kPorts[p]), &st)) { reply("error bad port"); return; }
    reply("port %c ddr=%02x port=%02x pin=%02x", kPorts[p], (unsigned)st.ddr, (unsigned)st.port, (unsigned)st.pin);
  } else if (!strcmp(cmd, "count") && n >= 2) {
    const int p = portIndex(a1[0]);
    if (p < 0 || strlen(a1) != 2) { reply("error bad pin"); return; }
    reply("count %c%c %lu", kPorts[p], a1[1], g_rising[p][a1[1] - '0']);
  } else if (!strcmp(cmd, "ocr1")) {
    const unsigned a = g_avr->data[0x88] | (g_avr->data[0x89] << 8);
    const unsigned b = g_avr->data[0x8A] | (g_avr->data[0x8B] << 8);
    const unsigned icr = g_avr->data[0x86] | (g_avr->data[0x87] << 8);
    reply("ocr1 a=%u b=%u icr=%u a_us=%u b_us=%u", a, b, icr, a / 2, b / 2); /* prescaler 8 */
  } else if (!strcmp(cmd, "time")) {
    reply("time %llu", (unsigned long long)(g_avr->cycle / (F_CPU_HZ / 1000000UL)));
  } else if (!strcmp(cmd, "quit")) {
    g_stop = 1;
  } else {
    reply("error unknown command: %s", cmd);
  }
}

static void onSignal(int s) { (void)s; g_stop = 1; }

static uint64_t wallUs(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (uint64_t)ts.tv_sec * 1000000ULL + (uint64_t)ts.tv_nsec / 1000ULL;
}

int main(int argc, char **argv) {
  const char *mcu = "atmega2560";
  memset(g_driven, -1, sizeof(g_driven));
  int realtime = 1, opt;
  while ((opt = getopt(argc, argv, "l:fm:")) != -1) {
    if (opt == 'l') snprintf(g_link, sizeof(g_link), "%s", optarg);
    else if (opt == 'f') realtime = 0;
    else if (opt == 'm') mcu = optarg;
    else { fprintf(stderr, "usage: %s [-l link] [-f] [-m mcu] firmware.elf\n", argv[0]); return 2; }
  }
  if (optind >= argc) { fprintf(stderr, "usage: %s [-l link] [-f] [-m mcu] firmware.elf\n", argv[0]); return 2; }
  setvbuf(stdout, NULL, _IOLBF, 0);
  signal(SIGINT, onSignal);
  signal(SIGTERM, onSignal);
  signal(SIGPIPE, SIG_IGN);

  /* simavr prints its own chatter on stdout: send it to stderr so stdout carries replies only. */
  fflush(stdout);
  const int saved_stdout = dup(1);
  dup2(2, 1);
  elf_firmware_t fw;
  memset(&fw, 0, sizeof(fw));
  if (elf_read_firmware(argv[optind], &fw) != 0) { fprintf(stderr, "cannot read %s\n", argv[optind]); return 1; }
  g_avr = avr_make_mcu_by_name(mcu);
  if (!g_avr) { fprintf(stderr, "unknown mcu %s\n", mcu); return 1; }
  avr_init(g_avr);
  fw.frequency = F_CPU_HZ;
  avr_load_firmware(g_avr, &fw);
  g_avr->frequency = F_CPU_HZ;
  g_avr->vcc = g_avr->avcc = g_avr->aref = 5000;
  g_avr->log = 1; /* errors only */

  /* pty: raw, non-blocking master; keep the slave open so host reconnects never see a hangup. */
  int slave = -1;
  char name[256];
  if (openpty(&g_master, &slave, name, NULL, NULL) != 0) { perror("openpty"); return 1; }
  struct termios tio;
  tcgetattr(slave, &tio);
  cfmakeraw(&tio);
  tcsetattr(slave, TCSANOW, &tio);
  fcntl(g_master, F_SETFL, fcntl(g_master, F_GETFL) | O_NONBLOCK);
  if (g_link[0]) {
    unlink(g_link);
    if (symlink(name, g_link) != 0) { perror("symlink"); return 1; }
  }

  uint32_t flags = 0;
  avr_ioctl(g_avr, AVR_IOCTL_UART_GET_FLAGS('0'), &flags);
  flags &= ~(AVR_UART_FLAG_STDIO | AVR_UART_FLAG_POLL_SLEEP);
  avr_ioctl(g_avr, AVR_IOCTL_UART_SET_FLAGS('0'), &flags);
  avr_irq_register_notify(avr_io_getirq(g_avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT), onUartOut, NULL);
  avr_irq_register_notify(avr_io_getirq(g_avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUT_XON), onXon, NULL);
  avr_irq_register_notify(avr_io_getirq(g_avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUT_XOFF), onXoff, NULL);
  avr_irq_t *uart_in = avr_io_getirq(g_avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_INPUT);
  for (int p = 0; p < NPORTS; ++p)
    for (int b = 0; b < 8; ++b) {
      avr_irq_t *irq = avr_io_getirq(g_avr, AVR_IOCTL_IOPORT_GETIRQ(kPorts[p]), b);
      if (irq) avr_irq_register_notify(irq, onPin, (void *)(intptr_t)(p * 8 + b));
    }

  fflush(stdout);
  dup2(saved_stdout, 1);
  close(saved_stdout);
  printf("pty %s\n", name);
  printf("ready\n");
  fflush(stdout);

  char line[256];
  size_t line_len = 0;
  const uint64_t wall0 = wallUs();
  avr_cycle_count_t next_poll = 0;
  int state = cpu_Running;
  fcntl(0, F_SETFL, fcntl(0, F_GETFL) | O_NONBLOCK);
  while (!g_stop && state != cpu_Done && state != cpu_Crashed) {
    state = avr_run(g_avr);
    if (g_avr->cycle < next_poll) continue;
    next_poll = g_avr->cycle + 1600; /* every 100 us of simulated time */
    enforceDriven();
    if (g_rx_len < sizeof(g_rx)) {
      const ssize_t r = read(g_master, g_rx + g_rx_len, sizeof(g_rx) - g_rx_len);
      if (r > 0) g_rx_len += (size_t)r;
    }
    while (g_rx_len > 0 && g_uart_xon) {
      avr_raise_irq(uart_in, g_rx[0]);
      memmove(g_rx, g_rx + 1, --g_rx_len);
    }
    char c;
    while (read(0, &c, 1) == 1) {
      if (c == '\n') {
        line[line_len] = 0;
        command(line);
        line_len = 0;
      } else if (line_len + 1 < sizeof(line)) {
        line[line_len++] = c;
      }
    }
    if (realtime) {
      const uint64_t sim_us = g_avr->cycle / (F_CPU_HZ / 1000000UL);
      const uint64_t wall = wallUs() - wall0;
      if (sim_us > wall + 2000) usleep((useconds_t)(sim_us - wall));
    }
  }
  if (state == cpu_Crashed) fprintf(stderr, "simavr: firmware crashed at pc 0x%x\n", g_avr->pc);
  if (g_link[0]) unlink(g_link);
  avr_terminate(g_avr);
  return state == cpu_Crashed ? 1 : 0;
}
