"""A real `imp daemon` on the simulated rig with its web console, for the console's tests:
the oven study on the study rig (10 Hz, nothing rendered), the console on a free port."""
import json
import os
import shutil
import signal
import subprocess
import tempfile
import time
import urllib.request


class ConsoleDaemon:
    # render: draw the frames (llvmpipe, 10 Hz), so that each session records its video.
    def __init__(self, imp, config_dir, console="127.0.0.1:0", name="console", render=False):
        config_dir = os.path.abspath(config_dir)
        self.dir = tempfile.mkdtemp(prefix="imp_%s_" % name)
        self.out = os.path.join(self.dir, "out")
        self.socket = os.path.join(self.dir, "ctl.sock")
        run = os.path.join(self.dir, "run.yaml")
        with open(run, "w") as f:
            f.write("rig: !include %s/sim/rig-study.yaml\n" % config_dir)
            f.write("board: !include %s/boards/hot-mixer-desk.yaml\n" % config_dir)
            f.write("prototype: !include %s/prototypes/oven.yaml\n" % config_dir)
            f.write("scenario: !include %s/sim/scenarios/oven-demo.yaml\n" % config_dir)
            f.write("render: {enabled: %s}\n" % ("true" if render else "false"))
            f.write("session: {study: %s/studies/oven-usability.yaml}\n" % config_dir)
        self.log = open(os.path.join(self.dir, "daemon.log"), "w")
        self.proc = subprocess.Popen([imp, "daemon", "--config", run, "--out", self.out, "--socket", self.socket,
                                      "--console", console], stderr=self.log, stdout=self.log)
        self.url = self._wait_console()
        with open(os.path.join(self.out, "console.json")) as f:
            where = json.load(f)
        self.token_file = where["token_file"]
        with open(self.token_file) as f:
            self.token = f.read().strip()
        self._wait_running()

    def _wait_console(self):
        path = os.path.join(self.out, "console.json")
        for _ in range(600):
            if self.proc.poll() is not None:
                raise RuntimeError("the daemon exited: " + self.daemon_log())
            if os.path.exists(path):
                with open(path) as f:
                    return json.load(f)["url"]
            time.sleep(0.1)
        raise RuntimeError("no console.json: " + self.daemon_log())

    def _wait_running(self):
        for _ in range(600):
            if self.proc.poll() is not None:
                raise RuntimeError("the daemon exited (%d): %s" % (self.proc.returncode, self.daemon_log()))
            try:
                with urllib.request.urlopen(self.url + "api/status", timeout=5) as r:
                    if json.load(r).get("state") == "running":
                        return
            except OSError:
                pass  # not listening yet, or the machine is slow: the daemon's state decides
            time.sleep(0.1)
        raise RuntimeError("the pipeline never ran: " + self.daemon_log())

    def daemon_log(self):
        self.log.flush()
        with open(os.path.join(self.dir, "daemon.log")) as f:
            return f.read()[-4000:]

    def timeline(self, participant, study="oven-usability"):
        path = os.path.join(self.out, "studies", study, "sessions", participant, "timeline.jsonl")
        with open(path) as f:
            return [json.loads(line) for line in f if line.strip()]

    def stop(self):
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(timeout=15)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self.log.close()
        shutil.rmtree(self.dir, ignore_errors=True)
