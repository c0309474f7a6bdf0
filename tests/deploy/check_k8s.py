"""Static checks of deploy/k8s/*.yaml (Debian's python3-yaml): the files
parse; every object has the keys the Kubernetes API requires of its kind
(REQUIRED below, from the API reference of each kind); the Deployment,
Service, HorizontalPodAutoscaler and PodDisruptionBudget refer to one
another consistently; every pod template meets the Pod Security Standard
"restricted" (RESTRICTED below, from the standard's table; a weakened copy
is shown to fail, so the check can fail); the serving pods carry Prometheus
scrape annotations naming their port and /metrics, and spread over zones
and nodes; the Deployment's container is the README's "Kubernetes" snippet
(every key the README sets has the README's value).  With --url, the probe
paths are fetched from that running ftmd-server; with --cli, the study
Job's shard script runs here, over a temporary directory for its volume,
once per index, and its shards, merged back in order, are what one
`ftmd batch` answers over the whole file.

Not checked (there is no cluster here, and none was used): that a
Kubernetes API server accepts the objects, that the image exists, how the
autoscaler, the disruption budget, the spread and the probes behave in a
cluster.

Usage: check_k8s.py DIR README [--url URL] [--cli FTMD].  Prints "ok - ..."
lines and "N passed, N failed"; exits 1 when a check failed.
"""
import argparse
import copy
import os
import re
import subprocess
import sys
import tempfile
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


# The fields the API requires of each kind (a dotted path; "[]" each item
# of a list), from the Kubernetes API reference (v1.29).
REQUIRED = {
    "*": ["apiVersion", "kind", "metadata.name"],
    "Deployment": ["spec.selector", "spec.template.metadata.labels",
                   "spec.template.spec.containers[].name",
                   "spec.template.spec.containers[].image"],
    "Job": ["spec.template.spec.containers[].name",
            "spec.template.spec.containers[].image",
            "spec.template.spec.restartPolicy"],
    "Service": ["spec.ports[].port"],
    "HorizontalPodAutoscaler": ["spec.scaleTargetRef.kind", "spec.scaleTargetRef.name",
                                "spec.maxReplicas"],
    "PodDisruptionBudget": ["spec.selector"],
    "PersistentVolumeClaim": ["spec.accessModes", "spec.resources.requests.storage"],
}


def missing(obj, path):
    """The dotted paths under obj that path names and obj lacks."""
    head, _, rest = path.partition(".")
    each = head.endswith("[]")
    key = head[:-2] if each else head
    if not isinstance(obj, dict) or key not in obj:
        return [key]
    values = obj[key] if each else [obj[key]]
    if each and not (isinstance(values, list) and values):
        return [head]
    return [f"{key}.{m}" for v in values if rest for m in missing(v, rest)]


# Volume types the restricted standard allows.
VOLUMES = {"configMap", "csi", "downwardAPI", "emptyDir", "ephemeral",
           "persistentVolumeClaim", "projected", "secret"}


def restricted(pod):
    """Where a pod spec breaks the Pod Security Standard "restricted" (with
    readOnlyRootFilesystem, which this project asks besides)."""
    out, sc = [], pod.get("securityContext", {})
    for key in ("hostNetwork", "hostPID", "hostIPC"):
        if pod.get(key):
            out.append(key)
    for v in pod.get("volumes", []):
        if not (set(v) - {"name"}) <= VOLUMES:
            out.append(f"volume {v.get('name')}: {sorted(set(v) - {'name'})}")
    for c in pod.get("initContainers", []) + pod["containers"]:
        csc, name = c.get("securityContext", {}), c.get("name")
        merged = {**sc, **csc}
        if merged.get("runAsNonRoot") is not True:
            out.append(f"{name}: runAsNonRoot")
        if merged.get("runAsUser") == 0:
            out.append(f"{name}: runAsUser 0")
        if merged.get("seccompProfile", {}).get("type") not in ("RuntimeDefault", "Localhost"):
            out.append(f"{name}: seccompProfile")
        if csc.get("allowPrivilegeEscalation") is not False:
            out.append(f"{name}: allowPrivilegeEscalation")
        if csc.get("privileged"):
            out.append(f"{name}: privileged")
        caps = csc.get("capabilities", {})
        if "ALL" not in caps.get("drop", []) or set(caps.get("add", [])) - {"NET_BIND_SERVICE"}:
            out.append(f"{name}: capabilities")
        if csc.get("readOnlyRootFilesystem") is not True:
            out.append(f"{name}: readOnlyRootFilesystem")
        if c.get("ports") and any(p.get("hostPort") for p in c["ports"]):
            out.append(f"{name}: hostPort")
    return out


def selects(selector, labels):
    return bool(selector.get("matchLabels")) and selector["matchLabels"].items() <= labels.items()


def check_pods(objects):
    """Pod Security "restricted" for every pod template, and a control."""
    pods = {kind: o["spec"]["template"]["spec"] for kind, o in objects.items()
            if kind in ("Deployment", "Job")}
    for kind, pod in pods.items():
        bad = restricted(pod)
        check(f"the {kind}'s pods meet Pod Security \"restricted\" (non-root, seccomp "
              f"RuntimeDefault, drop ALL, no privilege escalation, read-only root)",
              not bad, "; ".join(bad))
    weakened = copy.deepcopy(pods.get("Deployment", {"containers": [{}]}))
    weakened["containers"][0].get("securityContext", {}).pop("allowPrivilegeEscalation", None)
    weakened.pop("securityContext", None)
    check("  (control: the same pod without its pod securityContext and "
          "allowPrivilegeEscalation fails it)",
          {"ftmd: allowPrivilegeEscalation", "ftmd: seccompProfile"} <= set(restricted(weakened)))


def check_serving(deploy, pdb, hpa, container):
    """Scrape annotations, topology spread, the disruption budget."""
    template = deploy["spec"]["template"]
    labels, notes = template["metadata"]["labels"], template["metadata"].get("annotations", {})
    port = str(container["ports"][0]["containerPort"])
    check("the pods carry Prometheus scrape annotations: scrape, their port, /metrics",
          (notes.get("prometheus.io/scrape"), notes.get("prometheus.io/port"),
           notes.get("prometheus.io/path")) == ("true", port, "/metrics"), str(notes))
    spread = template["spec"].get("topologySpreadConstraints", [])
    keys = {t.get("topologyKey") for t in spread}
    check("the pods spread over zones and nodes (topologySpreadConstraints)",
          {"topology.kubernetes.io/zone", "kubernetes.io/hostname"} <= keys
          and all(selects(t.get("labelSelector", {}), labels) and t.get("maxSkew", 0) >= 1
                  and t.get("whenUnsatisfiable") in ("DoNotSchedule", "ScheduleAnyway")
                  for t in spread), str(spread))
    spec = pdb["spec"]
    check("the PodDisruptionBudget selects those pods", selects(spec["selector"], labels),
          str(spec["selector"]))
    check("it states one of minAvailable and maxUnavailable",
          ("minAvailable" in spec) != ("maxUnavailable" in spec), str(spec))
    floor = min(deploy["spec"].get("replicas", 1), hpa["spec"].get("minReplicas", 1))
    check(f"it lets a drain evict a pod (minAvailable < {floor} replicas)",
          isinstance(spec.get("minAvailable"), int) and 1 <= spec["minAvailable"] < floor,
          str(spec))


def check_job(job, cli):
    """The study Job: Indexed, its volume, and its shard script run here."""
    spec, pod = job["spec"], job["spec"]["template"]["spec"]
    check("the study Job is Indexed with a completion count",
          spec.get("completionMode") == "Indexed" and spec.get("completions", 0) >= 1)
    container = pod["containers"][0]
    env = {e["name"]: e["value"] for e in container.get("env", [])}
    check("its SHARDS is its completion count", env.get("SHARDS") == str(spec["completions"]))
    claims = {v["name"]: v["persistentVolumeClaim"]["claimName"] for v in pod.get("volumes", [])
              if "persistentVolumeClaim" in v}
    mounts = {m["mountPath"]: m["name"] for m in container.get("volumeMounts", [])}
    check("it writes to a claimed volume at /study", mounts.get("/study") in claims, str(mounts))
    if not cli:
        return
    script = container["command"][-1]
    with tempfile.TemporaryDirectory() as tmp:
        study, bin_dir = Path(tmp, "study"), Path(tmp, "bin")
        study.mkdir()
        bin_dir.mkdir()
        os.symlink(os.path.abspath(cli), bin_dir / "ftmd")
        # Eleven lines (not a multiple of the shards), one of them refused.
        lines = [f'{{"endpoint":"design","request":{{"r":0.0{k + 2},"fe":0.5}}}}' for k in range(10)]
        lines.insert(5, '{"endpoint":"design","request":{"fe":0.5}}')
        (study / "requests.ndjson").write_text("\n".join(lines) + "\n")
        n = int(env["SHARDS"])
        env_run = {**os.environ, "PATH": f"{bin_dir}:{os.environ['PATH']}", "SHARDS": str(n)}
        codes = [subprocess.run(["sh", "-ec", script.replace("/study", str(study))],
                                env={**env_run, "JOB_COMPLETION_INDEX": str(i)}).returncode
                 for i in range(n)]
        check(f"its shard script exits 0 for each of the {n} indexes (a refused line included)",
              codes == [0] * n, str(codes))
        shards = [(study / "results" / f"shard-{i}.ndjson").read_text().splitlines()
                  if (study / "results" / f"shard-{i}.ndjson").exists() else [] for i in range(n)]
        merged = [shards[k % n][k // n] for k in range(len(lines)) if k // n < len(shards[k % n])]
        whole = subprocess.run([cli, "batch"], input="\n".join(lines) + "\n",
                               capture_output=True, text=True).stdout.splitlines()
        check("its shards, merged in line order, are one ftmd batch over the whole file",
              merged == whole and len(whole) == len(lines) and not list(study.glob("results/*.part")),
              f"{len(merged)} merged lines, {len(whole)} whole")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("dir")
    parser.add_argument("readme")
    parser.add_argument("--url")
    parser.add_argument("--cli")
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
            kind = doc.get("kind")
            gaps = [g for r in REQUIRED["*"] + REQUIRED.get(kind, []) for g in missing(doc, r)]
            check(f"{path}: the {kind} {doc.get('metadata', {}).get('name')} has every key "
                  f"its kind requires", kind in REQUIRED and not gaps, "; ".join(gaps))

    expected = {"Deployment": "apps/v1", "Service": "v1",
                "HorizontalPodAutoscaler": "autoscaling/v2",
                "PodDisruptionBudget": "policy/v1", "Job": "batch/v1",
                "PersistentVolumeClaim": "v1"}
    for kind, version in expected.items():
        check(f"a {kind} of {version}",
              objects.get(kind, {}).get("apiVersion") == version,
              f"found {sorted(k for k in objects if k)}")
    if not all(kind in objects for kind in expected):
        return

    deploy, service, hpa, pdb, job = (objects[k] for k in list(expected)[:5])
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

    check_pods(objects)
    check_serving(deploy, pdb, hpa, container)
    check_job(job, args.cli)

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
