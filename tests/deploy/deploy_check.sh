#!/usr/bin/env bash
# The deploy recipes are checked, not only shipped (they cannot run here: no container runtime or
# cluster): the systemd unit passes systemd-analyze verify; the compose file and the Kubernetes
# manifests parse and start exactly the hosts of deploy/hosts-example.toml with --host; and that
# hosts file, with its DNS names replaced by loopback, runs the memo example on three "hosts" with
# `--hosts FILE --host NAME` only, giving the in-process digest; a host whose scenario file differs
# is refused, naming it.
# usage: deploy_check.sh SOURCE_DIR BIN_DIR
set -euo pipefail
SRC=$1 BIN=$2
TMP=$(mktemp -d)
PIDS=()
cleanup() { for p in "${PIDS[@]:-}"; do [[ -n "$p" ]] && kill -9 "$p" 2>/dev/null || true; done; rm -rf "$TMP"; }
trap cleanup EXIT

# 1. systemd: an instance of the template, with ExecStart pointing at this build's avfed.
if command -v systemd-analyze >/dev/null; then
  sed "s#/usr/local/bin/avfed#$BIN/avfed#" "$SRC/deploy/systemd/avfed-host@.service" > "$TMP/avfed-host@avfed-a.service"
  out=$(cd "$TMP" && SYSTEMD_LOG_LEVEL=warning systemd-analyze verify --man=no "$TMP/avfed-host@avfed-a.service" 2>&1 | grep -v -E "^$|Failed to (connect|open)" || true)
  if [[ -n "$out" ]]; then echo "$out"; echo "FAIL: systemd-analyze verify"; exit 1; fi
  echo "systemd unit: verified"
else
  echo "systemd unit: systemd-analyze not installed, skipped"
fi

# 2. compose and Kubernetes: each host of the hosts file started once, with --host NAME.
/usr/bin/python3 - "$SRC" <<'PY'
import sys, yaml, tomllib
src = sys.argv[1]
hosts = tomllib.load(open(f"{src}/deploy/hosts-example.toml", "rb"))
names = sorted(hosts["hosts"])
def host_of(args):
    assert args[0] == "run" and "--hosts" in args and "--host" in args, args
    return args[args.index("--host") + 1]
compose = yaml.safe_load(open(f"{src}/deploy/compose/compose.yaml"))
got = sorted(host_of(s["command"]) for s in compose["services"].values())
assert got == names == sorted(compose["services"]), (got, names)
for name, s in compose["services"].items():
    assert s["hostname"] == name == hosts["hosts"][name]["address"], name
docs = [d for d in yaml.safe_load_all(open(f"{src}/deploy/kubernetes/avfed-example.yaml")) if d]
services = sorted(d["metadata"]["name"] for d in docs if d["kind"] == "Service")
jobs = sorted(host_of(d["spec"]["template"]["spec"]["containers"][0]["args"]) for d in docs if d["kind"] == "Job")
assert services == jobs == names, (services, jobs, names)
print("compose and kubernetes: one service per host of the hosts file", names)
PY

# 3. The hosts file on loopback: three --host runs give the in-process digest.
sed -E 's/^address = "avfed-[abc]"/address = "127.0.0.1"/' "$SRC/deploy/hosts-example.toml" > "$TMP/hosts.toml"
SCEN="$SRC/scenarios/tmx3491-example.toml"
ref=$("$BIN/avfed" run "$SCEN" --executive inprocess | sed -n 's/^run digest: //p')
"$BIN/avfed" -q run "$SCEN" --hosts "$TMP/hosts.toml" --host avfed-b > "$TMP/b.log" 2>&1 & PIDS+=($!)
"$BIN/avfed" -q run "$SCEN" --hosts "$TMP/hosts.toml" --host avfed-c > "$TMP/c.log" 2>&1 & PIDS+=($!)
fed=$("$BIN/avfed" run "$SCEN" --hosts "$TMP/hosts.toml" --host avfed-a | sed -n 's/^run digest: //p')
wait "${PIDS[@]}" || { cat "$TMP/b.log" "$TMP/c.log"; echo "FAIL: a host failed"; exit 1; }
PIDS=()
echo "hosts file: in-process digest $ref, three hosts $fed"
[[ -n "$ref" && "$ref" == "$fed" ]] || { cat "$TMP/b.log" "$TMP/c.log"; echo "FAIL: digests differ"; exit 1; }
# 4. A host whose scenario differs from the master's by one byte (a comment) is refused, naming
#    itself and the master's host, before it starts anything.
{ cat "$SCEN"; echo "# one byte more on this host"; } > "$TMP/tmx3491-example.toml"
"$BIN/avfed" -q run "$SCEN" --hosts "$TMP/hosts.toml" --host avfed-a > "$TMP/a.log" 2>&1 & PIDS+=($!)
set +e
out=$(timeout 60 "$BIN/avfed" run "$TMP/tmx3491-example.toml" --hosts "$TMP/hosts.toml" --host avfed-b 2>&1)
rc=$?
set -e
kill -TERM "${PIDS[0]}" 2>/dev/null || true   # the master's host stops its own federates
timeout 10 tail --pid="${PIDS[0]}" -f /dev/null || true
PIDS=()
echo "host with another scenario: exit $rc: $out"
[[ $rc -eq 1 ]] || { echo "FAIL: exit $rc, expected 1"; exit 1; }
[[ "$out" == *"host 'avfed-b': its scenario $TMP/tmx3491-example.toml (fingerprint "*") differs from the one the master on host 'avfed-a' runs"* ]] ||
  { echo "FAIL: the refusal does not name both hosts"; exit 1; }
echo "PASS"
