/* it2-record: write every message heard on an LCM URL into an LCM log file
 * (the format of lcm-logger; lcm-logplayer and tools/replay read it).
 *
 *   it2-record --lcm-url URL FILE
 *
 * Why not lcm-logger: it keeps LCM's default queue of 30 messages per
 * subscription, so whenever it is descheduled for a millisecond while a
 * lockstep run publishes ~30000 messages/s, the reader thread drops the
 * rest (seen: 450 consecutive frames lost on a busy 2-core machine). Here
 * the queue is unbounded: a stall costs memory, never messages, and each
 * message keeps the time the reader thread received it.
 *
 * Stops on SIGINT or SIGTERM after taking in what is already queued; flushes
 * the file every 100 ms. Prints one summary line on stderr. Exit 0, 1 on an
 * error (one line), 2 on bad usage.
 */
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/select.h>
#include <sys/time.h>

#include <lcm/lcm.h>

struct recorder {
    lcm_eventlog_t *log;
    long long messages;
    int write_failed;
};

static volatile sig_atomic_t stop_requested;

static void on_signal(int sig)
{
    (void)sig;
    stop_requested = 1;
}

static void on_message(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    struct recorder *r = user;
    lcm_eventlog_event_t ev;
    memset(&ev, 0, sizeof ev);
    ev.timestamp = rbuf->recv_utime;
    ev.channellen = (int32_t)strlen(channel);
    ev.datalen = (int32_t)rbuf->data_size;
    ev.channel = (char *)channel;
    ev.data = rbuf->data;
    if (lcm_eventlog_write_event(r->log, &ev) != 0)
        r->write_failed = 1;
    r->messages++;
}

static long long now_ms(void)
{
    struct timeval tv;
    gettimeofday(&tv, NULL);
    return (long long)tv.tv_sec * 1000 + tv.tv_usec / 1000;
}

/* Handle messages until asked to stop; returns 0, or -1 on an LCM error. */
static int record(lcm_t *lcm, struct recorder *r)
{
    int fd = lcm_get_fileno(lcm);
    long long flushed = now_ms();
    while (!stop_requested && !r->write_failed) {
        fd_set fds;
        FD_ZERO(&fds);
        FD_SET(fd, &fds);
        struct timeval tv = {0, 100000};
        int n = select(fd + 1, &fds, NULL, NULL, &tv);
        if (n < 0 && errno != EINTR)
            return -1;
        if (n > 0 && lcm_handle(lcm) != 0)
            return -1;
        if (now_ms() - flushed >= 100) {
            fflush(r->log->f);
            flushed = now_ms();
        }
    }
    /* What the reader thread already queued belongs to the recording. */
    while (!r->write_failed && lcm_handle_timeout(lcm, 50) > 0) {
    }
    return 0;
}

int main(int argc, char **argv)
{
    if (argc != 4 || strcmp(argv[1], "--lcm-url") != 0) {
        fprintf(stderr, "usage: it2-record --lcm-url URL FILE\n");
        return 2;
    }
    struct recorder r = {0};
    r.log = lcm_eventlog_create(argv[3], "w");
    if (!r.log) {
        fprintf(stderr, "error: it2-record: %s: %s\n", argv[3], strerror(errno));
        return 1;
    }
    lcm_t *lcm = lcm_create(argv[2]);
    if (!lcm) {
        fprintf(stderr, "error: it2-record: cannot open LCM URL %s (try `make lcm-net`)\n", argv[2]);
        lcm_eventlog_destroy(r.log);
        return 1;
    }
    lcm_subscription_t *sub = lcm_subscribe(lcm, ".*", on_message, &r);
    lcm_subscription_set_queue_capacity(sub, 0);

    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);

    int rc = record(lcm, &r);
    lcm_unsubscribe(lcm, sub);
    lcm_destroy(lcm);
    lcm_eventlog_destroy(r.log);
    if (rc != 0 || r.write_failed) {
        fprintf(stderr, "error: it2-record: %s\n",
                r.write_failed ? "writing the log failed" : "LCM receive failed");
        return 1;
    }
    fprintf(stderr, "it2-record: %lld messages into %s\n", r.messages, argv[3]);
    return 0;
}
