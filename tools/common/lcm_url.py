"""A private LCM URL for one run: a multicast group and port no other run
picks, so runs in parallel never hear each other; ttl=0 keeps the traffic
on this machine. The port stays below Linux's ephemeral ports (32768 up),
which any process's socket may hold and so fail LCM's bind ("Address
already in use")."""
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
