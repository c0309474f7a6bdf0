"""Static checks of deploy/k8s/*.yaml (Debian's python3-yaml): the files
parse, hold a Deployment, a Service and a HorizontalPodAutoscaler whose
references agree, and the Deployment's container is the README's
"Kubernetes" snippet (every key the README sets has the README's value).
With --url, the probe paths are fetched from that running ftmd-server.

Not checked (no cluster here): that a Kubernetes API server accepts the
objects (schema validation), that the image exists, how the autoscaler and
the probes behave in a cluster.

Usage: check_k8s.py DIR README [--url URL].  Prints "ok - ..." lines and
"N passed, N failed"; exits 1 when a check failed.
"""
import argparse
import re
import sys
import urllib.request
from pathlib import Path

import yaml

results = []


def check(name, condition, detail=""):
    results.append(bool(condition))
    print(f"{'ok' if condition else 'not ok'} - {name}"
          + ("" if condition else f"  # {detail}"), flush=True)


def readme_container(readme):
    """The container of the README's yaml block under "Kubernetes"."""
    text = Path(readme).read_text()
    section = text[text.index("**Kubernetes.**"):]
    block = re.search(r"```yaml\n(.*?)```", section, re.S).group(1)
    return yaml.safe_load(block)["containers"][0]


def subset_mismatches(expected, actual, path=""):
    """Where actual lacks or differs from a value expected sets."""
    if isinstance(expected, dict):
        if not isinstance(actual, dict):
            return [f"{path}: {actual!r} is not a mapping"]
        out = []
        for key, value in expected.items():
            if key not in actual:
                out.append(f"{path}/{key} missing")
            else:
                out += subset_mismatches(value, actual[key], f"{path}/{key}")
        return out
    if isinstance(expected, list) and isinstance(actual, list) and len(expected) == len(actual):
        return [m for i, (e, a) in enumerate(zip(expected, actual))
                for m in subset_mismatches(e, a, f"{path}/{i}")]
    return [] if expected == actual else [f"{path}: {actual!r} != {expected!r}"]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("dir")
    parser.add_argument("readme")
    parser.add_argument("--url")
    args = parser.parse_args()

    objects = {}
    for path in sorted(Path(args.dir).glob("*.yaml")):
        try:
            docs = [d for d in yaml.safe_load_all(path.read_text()) if d is not None]
        except yaml.YAMLError as e:
            check(f"{path} parses as YAML", False, str(e).replace("\n", " "))
            continue
        check(f"{path} parses as YAML", docs)
        for doc in docs:
            objects[doc.get("kind")] = doc

    expected = {"Deployment": "apps/v1", "Service": "v1",
                "HorizontalPodAutoscaler": "autoscaling/v2"}
    for kind, version in expected.items():
        check(f"a {kind} of {version}",
              objects.get(kind, {}).get("apiVersion") == version,
              f"found {sorted(k for k in objects if k)}")
    if not all(kind in objects for kind in expected):
        return

    deploy, service, hpa = (objects[k] for k in expected)
    spec = deploy["spec"]
    pod_labels = spec["template"]["metadata"]["labels"]
    check("the Deployment's selector matches its pod labels",
          spec["selector"]["matchLabels"].items() <= pod_labels.items(),
          f"{spec['selector']} vs {pod_labels}")
    check("the Service selects those pods",
          service["spec"]["selector"].items() <= pod_labels.items(),
          f"{service['spec']['selector']} vs {pod_labels}")

    container = spec["template"]["spec"]["containers"][0]
    ports = {p.get("name"): p["containerPort"] for p in container["ports"]}
    targets = [p["targetPort"] for p in service["spec"]["ports"]]
    check("the Service's targetPort is the container's port",
          all(t in ports or t in ports.values() for t in targets),
          f"{targets} vs {ports}")

    ref = hpa["spec"]["scaleTargetRef"]
    check("the autoscaler scales that Deployment",
          (ref["kind"], ref["name"], ref["apiVersion"])
          == ("Deployment", deploy["metadata"]["name"], deploy["apiVersion"]),
          str(ref))
    check("the autoscaler's bounds are sane (1 <= min <= max)",
          1 <= hpa["spec"]["minReplicas"] <= hpa["spec"]["maxReplicas"])
    uses_cpu = any(m.get("resource", {}).get("name") == "cpu"
                   for m in hpa["spec"]["metrics"])
    check("a CPU target has a CPU request to measure against",
          not uses_cpu or "cpu" in container["resources"].get("requests", {}))

    mismatches = subset_mismatches(readme_container(args.readme), container)
    check("the container is the README's (image, port, env, limits, probes, "
          "preStop, security)", not mismatches, "; ".join(mismatches))
    threads = {e["name"]: e["value"] for e in container["env"]}.get("FTMD_THREADS")
    check("FTMD_THREADS equals the CPU limit (README: the default would be "
          "the node's cores)", threads == str(container["resources"]["limits"]["cpu"]))

    if args.url:
        for probe in ("livenessProbe", "readinessProbe"):
            path = container[probe]["httpGet"]["path"]
            try:
                status = urllib.request.urlopen(args.url + path, timeout=10).status
            except OSError as e:
                status = e
            check(f"the {probe} path {path} answers 200 on a running server",
                  status == 200, str(status))


if __name__ == "__main__":
    main()
    bad = results.count(False)
    print(f"{len(results) - bad} passed, {bad} failed")
    sys.exit(1 if bad else 0)
