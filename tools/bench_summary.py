#!/usr/bin/env python3
"""Summarises bench_transport's JSON: per size, layer vs raw Fast DDS (median
over repetitions of each run's median one-way latency, and throughput), and
the ratio layer / raw. Usage: tools/bench_summary.py build/release/bench/transport.json"""
import json
import sys


def medians(path):
    data = json.load(open(path))
    out = {}
    for b in data["benchmarks"]:
        if b.get("aggregate_name") != "median":
            continue
        kind, variant, size = b["run_name"].split("/")[:3]
        if variant == "paired":
            out[("paired", "layer", size)] = (b["layer_median_us"], None, None)
            out[("paired", "raw_fastdds", size)] = (b["raw_median_us"], None, None)
            continue
        value = b["median_us"] if kind == "latency" else b["items_per_second"]
        out[(kind, variant, size)] = (value, b.get("p99_us"), b.get("bytes_per_second"))
    return data["context"], out


def main():
    context, m = medians(sys.argv[1])
    print(f"machine: {context['num_cpus']} CPUs at {context['mhz_per_cpu']} MHz, {context['date']}")
    print(f"{'measure':10} {'size':>8} {'layer':>10} {'raw':>10} {'layer/raw':>10}")
    for kind, unit in (("paired", "us, one-way median, alternating"), ("latency", "us, one-way median"),
                       ("throughput", "msg/s")):
        for size in ("1024", "65536", "1048576"):
            layer, raw = m.get((kind, "layer", size)), m.get((kind, "raw_fastdds", size))
            if not layer or not raw:
                continue
            print(f"{kind:10} {size:>8} {layer[0]:10.1f} {raw[0]:10.1f} {layer[0] / raw[0]:10.3f}  ({unit})")
    plain = [v for k, v in m.items() if k[1] == "layer_plain_datasharing"]
    if plain:
        print(f"latency plain 1 MiB type with data-sharing: {plain[0][0]:.1f} us (p99 {plain[0][1]:.0f} us)")


if __name__ == "__main__":
    main()
