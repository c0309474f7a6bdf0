"""The man pages (docs/man/) against the programs: every option of
server/config.c's tables with its variable and its default, the options and
endpoints `ftmd --help` prints, the design criteria of api/openapi.json, the
server's routes; each page renders with no groff warning.
Usage: python3 tests/server/man_pages.py BUILD.  Prints "ok - " / "not ok - "
lines; exits 1 on a failure."""
import json
import re
import subprocess
import sys

build = sys.argv[1]
failed = 0


def check(good, what):
    global failed
    failed += not good
    print(("ok - " if good else "not ok - ") + what)


def page(path):
    """The page's text as groff reads it, with \\- as - ."""
    return open(path).read().replace("\\-", "-")


server, cli = page("docs/man/ftmd-server.8"), page("docs/man/ftmd.1")
config = open("server/config.c").read()

# Numeric options: {"--flag", "FTMD_VAR", lo, hi, default, AT(member)}.
numeric = re.findall(r'\{"(--[a-z-]+)", "(FTMD_[A-Z_]+)", [^,]+, [^,]+, (\d+),', config)
text = re.findall(r'\{"(--[a-z-]+)", "(FTMD_[A-Z_]+)", [a-z_]+\}', config)
check(len(numeric) >= 15 and len(text) >= 3,
      f"server/config.c's tables read: {len(numeric)} numeric, {len(text)} text options")
documented = set(re.findall(r'^\.BI? (--[a-z-]+)', server, re.M))
for flag, var, default in numeric:
    # The option's paragraph: from its .BI line to the next .TP.
    m = re.search(r'^\.BI ' + re.escape(flag) + r' .*?(?=^\.TP|^\.SH)', server, re.M | re.S)
    para = m.group(0) if m else ""
    # --threads defaults to the cores (0 in the table means that).
    want = "the number of cores" if flag == "--threads" else f"default {default})"
    check(var in para and want in para, f"ftmd-server.8 documents {flag} ({var}, {want.rstrip(')')})")
for flag, var in text:
    check(flag in documented and var in server, f"ftmd-server.8 documents {flag} ({var})")
known = {f for f, *_ in numeric} | {f for f, _ in text} | {"--quiet", "--help"}
check(documented <= known and {"--quiet", "--help"} <= documented,
      f"ftmd-server.8 documents no option the server lacks ({sorted(documented - known)})")
usage = subprocess.run([f"{build}/ftmd-server", "--help"], capture_output=True, text=True).stdout
check(set(re.findall(r'^  (--[a-z-]+)', usage, re.M)) == known,
      "ftmd-server --help and the man page name the same options")

help_text = subprocess.run([f"{build}/ftmd", "--help"], capture_output=True, text=True).stdout
endpoints = re.findall(r'^  ([a-z-]+) +\{', help_text, re.M)
check(len(endpoints) >= 6, f"ftmd --help lists {len(endpoints)} endpoints")
for e in endpoints:
    check(re.search(r'^\.B ' + re.escape(e) + '$', cli, re.M) is not None,
          f"ftmd.1 has the endpoint {e}")
    check(f"/{e}" in server, f"ftmd-server.8 names POST /{e}")
cli_options = set(re.findall(r'\[(--[a-z-]+)', help_text)) | {"--help", "--version"}
for o in sorted(cli_options):
    check(re.search(r'^\.BI? ' + re.escape(o) + r'( |$)', cli, re.M) is not None,
          f"ftmd.1 documents {o}")
check("ftmd batch" in cli and "batch" in help_text, "ftmd.1 documents ftmd batch")
doc = json.load(open("api/openapi.json"))
for c in doc["components"]["schemas"]["DesignParameters"]["properties"]["criterion"]["enum"]:
    check(c in cli, f"ftmd.1 names the criterion {c}")
for route in ["/batch", "/problems/", "/openapi.json", "/healthz", "/readyz", "/metrics",
              "text/event-stream", "text/csv", "ETag", "X-Request-Id"]:
    check(route in server, f"ftmd-server.8 names {route}")
for p in ["docs/man/ftmd-server.8", "docs/man/ftmd.1"]:
    r = subprocess.run(["groff", "-man", "-ww", "-z", p], capture_output=True, text=True)
    check(r.returncode == 0 and r.stderr == "", f"{p} renders with no groff warning {r.stderr[:200]}")
sys.exit(1 if failed else 0)
