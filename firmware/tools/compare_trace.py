#!/usr/bin/python3
"""Compares the firmware's SIL trace (float, FastTrig, under QEMU) with the host reference
(double, std trig, the library's rk4_step): every 10 ms sample, per column, against the
tolerances derived in docs/firmware.md. Also the fault code and the tick it latched at must be
identical. Usage: compare_trace.py FIRMWARE_STDERR HOST_STDOUT; exit 0 when within tolerance.
"""
import sys

COLUMNS = ["q1", "q2", "qref1", "qref2", "tau1", "tau2", "effort1", "effort2", "patient1",
           "patient2", "fault"]
# Derivation in docs/firmware.md ("SIL against the host"). Units: rad, N m.
TOLERANCE = {"q1": 2e-5, "q2": 2e-5, "qref1": 1e-5, "qref2": 1e-5, "tau1": 8e-3, "tau2": 1e-3,
             "effort1": 0.05, "effort2": 0.05, "patient1": 1e-5, "patient2": 1e-5, "fault": 0}


def load(path):
    trace, summary = {}, {}
    for line in open(path):
        parts = line.split()
        if parts and parts[0] == "T":
            trace[int(parts[1])] = [float(v) for v in parts[2:]]
        elif parts and parts[0] == "S" and len(parts) == 3:
            summary[parts[1]] = parts[2]
    return trace, summary


def main():
    fw, fw_sum = load(sys.argv[1])
    host, host_sum = load(sys.argv[2])
    ok = True
    if sorted(fw) != sorted(host) or not fw:
        print("compare: the traces have different samples (%d vs %d)" % (len(fw), len(host)))
        return 1
    for i, name in enumerate(COLUMNS):
        worst, at = 0.0, 0
        for k in fw:
            d = abs(fw[k][i] - host[k][i])
            if d > worst:
                worst, at = d, k
        good = worst <= TOLERANCE[name]
        ok &= good
        print("compare: %-9s max |firmware - host| = %.3e (tick %5d)  tolerance %.1e  %s"
              % (name, worst, at, TOLERANCE[name], "ok" if good else "FAIL"))
    for key in ("fault", "fault_tick", "exit_code"):
        same = fw_sum.get(key) == host_sum.get(key)
        ok &= same
        print("compare: %-10s firmware %s host %s  %s" % (key, fw_sum.get(key),
                                                         host_sum.get(key),
                                                         "ok" if same else "FAIL"))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
