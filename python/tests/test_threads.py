"""Two Python threads calling the library at once get what serial calls get: the extension
keeps no process-wide state (it binds library functions; no stream is redirected, no file
shared) and releases the GIL around the numerical work, so the calls overlap."""

from __future__ import annotations

import concurrent.futures as cf

import numpy as np

import exoleg


def _simulate(leg):
    return exoleg.simulate(leg, state=(-0.3, 0.0, 1.2, 0.0), t_end=4.0, dt_out=0.002,
                           integrator="dop853")


def _identify(log):
    return exoleg.identify(log, height=1.75, mass=70.0, cutoff=10)


def test_simulate_and_identify_on_two_threads_equal_serial_calls():
    leg = exoleg.LegModel(height=1.75, mass=70.0)
    # A swing released from rest: motion enough for identification with the prior.
    log = _simulate(exoleg.LegModel(height=1.90, mass=90.0))
    sim_serial = _simulate(leg)
    ident_serial = _identify(log)
    with cf.ThreadPoolExecutor(max_workers=2) as pool:
        for _ in range(3):
            sims = [pool.submit(_simulate, leg) for _ in range(2)]
            idents = [pool.submit(_identify, log) for _ in range(2)]
            for f in sims:
                s = f.result()
                np.testing.assert_array_equal(s.x, sim_serial.x)
                np.testing.assert_array_equal(s.t, sim_serial.t)
                assert s.stats.steps == sim_serial.stats.steps
            for f in idents:
                r = f.result()
                assert r.parameters == ident_serial.parameters
                assert r.std_errors == ident_serial.std_errors
                np.testing.assert_array_equal(r.rms_residual, ident_serial.rms_residual)
