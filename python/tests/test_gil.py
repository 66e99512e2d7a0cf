"""The GIL is released inside a flight and a campaign: the main thread runs meanwhile.

A thread flies while the main thread counts. Were the GIL held for the flight, the main
thread would stop for its whole length (one gap as long as the flight); released, the longest
gap between two counts is a scheduling pause, a small part of the flight.
"""

import threading
import time

import ascent


def longest_pause_while(work):
    """Runs `work` in a thread, counting in this one; (longest gap, work's duration, counts)."""
    done = threading.Event()
    span = {}

    def run():
        start = time.perf_counter()
        work()
        span["s"] = time.perf_counter() - start
        done.set()

    thread = threading.Thread(target=run)
    last = time.perf_counter()
    longest, counts = 0.0, 0
    thread.start()
    while not done.is_set():
        now = time.perf_counter()
        longest = max(longest, now - last)
        last = now
        counts += 1
    thread.join()
    return longest, span["s"], counts


def slow_flight():
    """The seed with a fine output grid and tight tolerances: one flight of about 0.3 s."""
    s = ascent.Scenario.seed()
    s.update({"output.step_s": 0.02, "integrator.rtol": 1e-13, "integrator.atol": 1e-13})
    return s


def test_a_flight_in_a_thread_lets_the_main_thread_count():
    scenario = slow_flight()
    longest, duration, counts = longest_pause_while(lambda: scenario.fly())
    assert duration > 0.1, duration
    assert counts > 1000
    assert longest < 0.5 * duration, (longest, duration)


def test_a_campaign_in_a_thread_lets_the_main_thread_count():
    # 2,000 seed flights on one thread: about 0.3 s (400 took 0.075 s once the seed ascent
    # got faster, too short for the gap test to mean anything).
    longest, duration, counts = longest_pause_while(
        lambda: ascent.montecarlo(runs=2000, seed=1, threads=1)
    )
    assert duration > 0.1, duration
    assert longest < 0.5 * duration, (longest, duration)
