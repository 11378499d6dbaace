#!/usr/bin/env python3
"""Runs sealed to this machine (scripts/sealed.sh, scripts/ee_runs.py):
- a run of explore.launch, checked while it runs from inside its namespace: the namespace's
  only interface is loopback, the run's master, XML-RPC and TCPROS servers listen there, and the
  namespace is not the test's own (or, under make test, which seals the whole suite, is the
  suite's);
- EE_SEALED=0 runs unsealed, in the test's own namespace;
- unsealed, a run whose master port another process holds is started again on a new port.
Needs the workspace's setup.bash sourced (make test does); starts its own masters."""
import json
import os
import socket
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "scripts"))
import ee_runs  # noqa: E402

# Inside the run's namespace: start the run, wait until the manager and the simulator are up,
# then report the interfaces, the listening TCP sockets and the namespace, and stop the run.
INSIDE = r'''
roslaunch -p 11311 entropy_explorer explore.launch world:=default seed:=1 real_time_factor:=1 \
  max_sim_time:=300 > "$1" 2>&1 &
launch=$!
for _ in $(seq 300); do
  nodes=$(rosnode list 2>/dev/null || true)
  case "$nodes" in *"/manager"*"/simulator"*|*"/simulator"*"/manager"*) break;; esac
  sleep 0.3
done
sleep 2
/usr/bin/python3 - <<'PY'
import json, os
listen = []
for name in ("/proc/net/tcp", "/proc/net/tcp6"):
    with open(name) as f:
        for line in f.readlines()[1:]:
            cols = line.split()
            if cols[3] == "0A":  # LISTEN
                listen.append(cols[1])
with open("/proc/net/dev") as f:  # this namespace's (sysfs shows the mounter's)
    interfaces = sorted(l.split(":")[0].strip() for l in f.readlines()[2:])
print(json.dumps({"interfaces": interfaces, "listening": listen,
                  "netns": os.readlink("/proc/self/ns/net"), "nodes": os.environ.get("NODES", "")}))
PY
kill -INT $launch; wait $launch || true
'''


class SealedRun(unittest.TestCase):
    def test_a_run_listens_only_inside_its_loopback_namespace(self):
        if ee_runs.sealing() == "unsealed":
            self.skipTest("network namespaces are not allowed on this machine")
        with tempfile.TemporaryDirectory() as d:
            p = subprocess.run([ee_runs.SEALED, "bash", "-c", INSIDE, "inside",
                                os.path.join(d, "launch.log")],
                               env=ee_runs.ros_env(11311), stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, timeout=300)
            out = p.stdout.decode(errors="replace").strip().splitlines()
            self.assertTrue(out, p.stderr.decode(errors="replace"))
            report = json.loads(out[-1])
        self.assertEqual(report["interfaces"], ["lo"])
        # master, rosout, the manager's XML-RPC and TCPROS servers, the launch's own: several
        self.assertGreaterEqual(len(report["listening"]), 5, report)
        if os.environ.get("EE_SEALED_NS") == "1":
            # make test runs the tests sealed already: the run shares the suite's namespace,
            # which must be as sealed as the run's
            self.assertEqual(report["netns"], os.readlink("/proc/self/ns/net"))
        else:
            self.assertNotEqual(report["netns"], os.readlink("/proc/self/ns/net"))

    def test_opt_out_runs_in_this_namespace(self):
        env = dict(ee_runs.ros_env(0), EE_SEALED="0")
        mode = subprocess.run([ee_runs.SEALED, "--mode"], env=env, stdout=subprocess.PIPE)
        self.assertEqual(mode.stdout.decode().strip(), "unsealed")
        p = subprocess.run([ee_runs.SEALED, "readlink", "/proc/self/ns/net"], env=env,
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        self.assertEqual(p.returncode, 0)
        self.assertEqual(p.stdout.decode().strip(), os.readlink("/proc/self/ns/net"))
        self.assertEqual(p.stderr.decode(), "")  # an explicit opt-out says nothing

    def test_no_command_is_a_usage_error(self):
        p = subprocess.run([ee_runs.SEALED], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        self.assertEqual(p.returncode, 2)
        self.assertIn("usage", p.stderr.decode())

    def test_unsealed_port_clash_is_retried_on_a_new_port(self):
        # Bound, not listening: connections are refused (no master there), binds fail, as when
        # another process took the port between free_port() and roslaunch's bind.
        holder = socket.socket()
        holder.bind(("", 0))
        port = holder.getsockname()[1]
        old = os.environ.get("EE_SEALED")
        os.environ["EE_SEALED"] = "0"
        try:
            with tempfile.TemporaryDirectory() as d:
                launch = os.path.join(d, "done.launch")
                with open(launch, "w") as f:
                    f.write('<launch><node name="done" pkg="entropy_explorer" type="validate_world"'
                            ' args="$(find entropy_explorer)/config/worlds/default.yaml"'
                            ' required="true"/></launch>\n')
                log = os.path.join(d, "launch.log")
                code, _ = ee_runs.roslaunch(["roslaunch", "-p", str(port), launch], port, 120, log)
                with open(log) as f:
                    text = f.read()
        finally:
            holder.close()
            if old is None:
                os.environ.pop("EE_SEALED")
            else:
                os.environ["EE_SEALED"] = old
        self.assertEqual(code, 0, text)
        self.assertNotIn("-p %d " % port, text.splitlines()[0])  # the last try used another port


if __name__ == "__main__":
    import rosunit
    # --gtest_output=xml:PATH (from CMakeLists.txt) names the result file.
    rosunit.unitrun("entropy_explorer", "sealed_run", "__main__")
