"""Several instances in one process, threads, and instance lifetime (memory)."""

import gc
import os
import threading

import numpy as np

from fmu_helpers import Slave, winter_run

H = 1e-3
N = 344


def test_two_instances_with_different_parameters_do_not_interfere(env):
    params = [{"damper": 1, "c_o": 120.0}, {"damper": 2, "K": 500.0}]
    alone = [winter_run(env, p) for p in params]
    slaves = [Slave(env, f"knee{i}") for i in range(2)]
    try:
        for s, p in zip(slaves, params):
            s.instantiate()
            s.initialize({"thigh_source": 2, **p})
        rows = [[], []]
        for _ in range(N):  # interleaved, step by step
            for s, r in zip(slaves, rows):
                s.step(H)
                r.append(s.outputs())
    finally:
        for s in slaves:
            s.close()
    for a, r in zip(alone, rows):
        assert np.array_equal(a, np.array(r))
    assert not np.array_equal(alone[0], alone[1])


def test_eight_instances_in_parallel_threads_match_sequential_runs(env):
    params = [{"damper": 1 + i % 2, "c_o": 100.0 + 20 * i, "C": 1e-3 * (1 + i)} for i in range(8)]
    sequential = [winter_run(env, p) for p in params]
    # fmpy loads the library in the constructor (it changes the working directory
    # meanwhile), so build the instances here and only step them in the threads.
    slaves = [Slave(env, f"knee{i}") for i in range(8)]
    results = [None] * 8
    errors = []
    barrier = threading.Barrier(8)

    def work(i):
        try:
            s = slaves[i]
            s.instantiate()
            s.initialize({"thigh_source": 2, **params[i]})
            barrier.wait()
            results[i] = s.run(N, H)
        except Exception as e:  # reported below
            errors.append((i, repr(e)))
            barrier.abort()

    threads = [threading.Thread(target=work, args=(i,)) for i in range(8)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for s in slaves:
        s.close()
    assert errors == []
    for i in range(8):
        assert np.array_equal(results[i], sequential[i]), f"instance {i} differs"


def resident_bytes():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


MEMORY_BOUND = 2 * 1024 * 1024  # bytes of resident-set growth over 10,000 cycles


def test_instantiate_free_cycles_do_not_leak(env):
    """10,000 fmi2Instantiate/fmi2FreeInstance cycles on one loaded library, each
    also initializing, stepping once and reading the outputs."""
    slave = Slave(env)

    def cycle():
        slave.instantiate()
        slave.initialize({"thigh_source": 2})
        slave.step(H)
        slave.outputs()
        slave.free_instance()

    try:
        for _ in range(200):  # warm-up: allocator pools, lazily initialized statics
            cycle()
        gc.collect()
        before = resident_bytes()
        for _ in range(10_000):
            cycle()
        gc.collect()
        after = resident_bytes()
    finally:
        slave.close()
    growth = after - before
    print(
        f"resident memory: {before / 2**20:.2f} MiB before, {after / 2**20:.2f} MiB after "
        f"10,000 cycles: growth {growth / 1024:.0f} KiB (bound {MEMORY_BOUND / 1024:.0f} KiB)"
    )
    assert growth < MEMORY_BOUND
