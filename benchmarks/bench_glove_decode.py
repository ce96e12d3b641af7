"""Glove frame decoding throughput on one core (target: >= 50,000 frames/s, 100x a 500 Hz glove).

Reference in the same run: copying the same bytes through a pty with no decoding (what the link alone costs), interleaved
with the decoding (gift.bench.interleaved: 7 pairs; --quick 3).
Run: .venv/bin/python benchmarks/bench_glove_decode.py [--quick] [--json OUT]
"""

import argparse, json, os, statistics, sys, threading, time
import numpy as np
from gift.glove_protocol import FrameDecoder, encode_sample


def frames(n, seed=0):
    rng = np.random.default_rng(seed)
    adc = rng.integers(0, 4096, (n, 10))
    imu = rng.integers(-32768, 32767, (n, 3))
    return b"".join(encode_sample(k, 2000 * k, adc[k], imu[k], 0) for k in range(n))


def decode_rate(stream, n, chunk=4096):
    d = FrameDecoder()
    t = time.perf_counter()
    got = 0
    for i in range(0, len(stream), chunk):
        got += len(d.feed(stream[i : i + chunk])[0])
    dt = time.perf_counter() - t
    assert got == n, (got, n)
    return n / dt


def pty_rate(stream, n, chunk=4096):
    import tty

    m, s = os.openpty()
    tty.setraw(s)
    tty.setraw(m)

    def writer():
        for i in range(0, len(stream), chunk):
            os.write(m, stream[i : i + chunk])

    th = threading.Thread(target=writer)
    t = time.perf_counter()
    th.start()
    got = 0
    while got < len(stream):
        got += len(os.read(s, 65536))
    dt = time.perf_counter() - t
    th.join()
    os.close(m)
    os.close(s)
    return n / dt


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--json")
    a = ap.parse_args(argv)
    n, reps = (20_000, 3) if a.quick else (200_000, 7)
    stream = frames(n)
    from gift.bench import interleaved, interleaved_row, verdict

    res = interleaved(lambda: decode_rate(stream, n), lambda: pty_rate(stream, n), pairs=reps, ratio=lambda o, r: o / r)
    dec, ref = res["ours"], res["reference"]
    row = interleaved_row("glove frames decoded per second, one core", res, ">= 50000 frames/s",
                          verdict(res["ours_each"], lambda v: v >= 50_000), reference_name="pty bytes read, no decoding (frames/s)")
    print(
        f"decode {dec:,.0f} frames/s; pty alone {ref:,.0f} frames/s; ratio {res['ratio']:.2f} (pairs {res['spread'][0]:.2f}-{res['spread'][1]:.2f}); "
        f"target 50,000: {row['met']}"
    )
    if a.json:
        open(a.json, "w").write(json.dumps(row, indent=1))
    return row


if __name__ == "__main__":
    main()
