"""LCM URLs. A private one for one run: a multicast group and port no other run
picks, so runs in parallel never hear each other; ttl=0 keeps the traffic
on this machine. The port stays below Linux's ephemeral ports (32768 up),
which any process's socket may hold and so fail LCM's bind ("Address
already in use"). And the well-known one, LCM's default, where the viewers
listen unless told otherwise, with the receive buffer a listener asks for."""
import os
import random

PORT_LOW, PORT_HIGH = 20000, 32767


def private_port(rng):
    """A port of PORT_LOW..PORT_HIGH drawn from rng (a random.Random)."""
    return rng.randint(PORT_LOW, PORT_HIGH)


def private_url(salt=""):
    """udpm://239.255.A.B:PORT?ttl=0, drawn from the OS's randomness, the
    process id and salt (e.g. the run's seed)."""
    r = random.Random(f"{os.getpid()}-{salt}-{os.urandom(8).hex()}")
    return "udpm://239.255.%d.%d:%d?ttl=0" % (
        r.randint(1, 254), r.randint(1, 254), private_port(r))


# LCM's own default URL: a fixed, well-known place to watch a run.
DEFAULT_URL = "udpm://239.255.76.67:7667?ttl=0"

# Kernel receive buffer a listener asks for: the default (~208 KiB, ~200
# packets at loopback truesize) overflows in a few ms of stall at lockstep
# pace. The kernel caps it at net.core.rmem_max.
RECV_BUF = 8 * 1024 * 1024


def listen_url(url):
    """url with a larger receive buffer for a listener (udpm:// only, and
    only when the URL does not choose one)."""
    if not url.startswith("udpm://") or "recv_buf_size=" in url:
        return url
    return url + ("&" if "?" in url else "?") + "recv_buf_size=%d" % RECV_BUF
