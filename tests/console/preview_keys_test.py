#!/usr/bin/env python3
"""`imp run --study ... --preview` (the operator's OpenCV window at the station): its keys
pressed as a person would, under Xvfb with xdotool - n next task, m mark, a abort, q stop -
and each found on the session's timeline in order. Exit 77 (skipped) without Xvfb, xdotool
or a build with highgui."""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time


def xvfb():
    """A display number of its own (not -displayfd, which may pick a number whose socket is
    gone), ready once its socket exists - as cli_test's PrivateXvfb."""
    for n in range(300 + os.getpid() % 100, 500):
        sock = "/tmp/.X11-unix/X%d" % n
        if os.path.exists(sock) or os.path.exists("/tmp/.X%d-lock" % n):
            continue
        proc = subprocess.Popen(["Xvfb", ":%d" % n, "-screen", "0", "1280x1024x24", "-nolisten", "tcp"],
                                stderr=subprocess.DEVNULL)
        for _ in range(1000):
            if os.path.exists(sock) or proc.poll() is not None:
                break
            time.sleep(0.01)
        if os.path.exists(sock):
            return proc, ":%d" % n
        proc.kill()
        proc.wait()
    raise RuntimeError("no free X display")


def run_xdotool(env, *args):
    return subprocess.run(["xdotool", *args], env=env, capture_output=True, text=True, timeout=30)


def timeline(out):
    path = os.path.join(out, "studies", "oven-usability", "sessions", "P01", "timeline.jsonl")
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip().endswith("}")]


def wait_for(out, predicate, seconds=20):
    end = time.time() + seconds
    while time.time() < end:
        lines = timeline(out)
        if predicate(lines):
            return lines
        time.sleep(0.1)
    raise AssertionError("timeline: %r" % [l["kind"] for l in timeline(out)])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--imp", required=True)
    ap.add_argument("--config-dir", required=True)
    args = ap.parse_args()
    if not shutil.which("Xvfb") or not shutil.which("xdotool"):
        print("no Xvfb or xdotool: skipped")
        sys.exit(77)
    d = tempfile.mkdtemp(prefix="imp_preview_")
    cfg = args.config_dir
    with open(os.path.join(d, "run.yaml"), "w") as f:
        f.write("rig: !include %s/sim/rig-study.yaml\nboard: !include %s/boards/hot-mixer-desk.yaml\n" % (cfg, cfg))
        f.write("prototype: !include %s/prototypes/oven.yaml\n" % cfg)
        f.write("scenario: !include %s/sim/scenarios/oven-demo.yaml\nrender: {enabled: false}\n" % cfg)
    server, display = xvfb()
    env = dict(os.environ, DISPLAY=display)
    out = os.path.join(d, "out")
    log = open(os.path.join(d, "run.log"), "w")
    imp = subprocess.Popen([args.imp, "run", "--config", os.path.join(d, "run.yaml"), "--study",
                            cfg + "/studies/oven-usability.yaml", "--participant", "P01", "--group", "A", "--preview",
                            "--pace", "realtime", "--frames", "1200", "--out", out], env=env, stdout=log, stderr=log)
    try:
        window = None
        for _ in range(600):
            if imp.poll() is not None:
                text = open(os.path.join(d, "run.log")).read()
                if "highgui" in text:
                    print("this build has no highgui: skipped")
                    sys.exit(77)
                raise AssertionError("imp run ended before its window showed")
            found = run_xdotool(env, "search", "--name", "imp session").stdout.split()
            if found:
                window = found[0]
                break
            time.sleep(0.1)
        assert window, "no preview window within 60 s"
        run_xdotool(env, "windowfocus", "--sync", window)
        wait_for(out, lambda l: any(x["kind"] == "session_start" for x in l))
        for key, done in (("n", lambda l: any(x["kind"] == "task_start" for x in l)),
                          ("m", lambda l: any(x["kind"] == "mark" and "key m" in x.get("note", "") for x in l)),
                          ("a", lambda l: any(x["kind"] == "task_end" and x["outcome"] == "aborted" for x in l)),
                          ("q", lambda l: any(x["kind"] == "session_end" for x in l))):
            run_xdotool(env, "key", key)  # to the focused window, as typed
            wait_for(out, done)
        kinds = [x["kind"] for x in timeline(out) if x["kind"] in ("task_start", "mark", "task_end", "session_end")]
        assert kinds[:4] == ["task_start", "mark", "task_end", "session_end"], kinds
        print("preview keys: ok")
    except Exception:
        log.flush()
        print(open(os.path.join(d, "run.log")).read()[-3000:], file=sys.stderr)
        raise
    finally:
        imp.kill()
        imp.wait()
        server.kill()
        server.wait()
        shutil.rmtree(d, ignore_errors=True)


if __name__ == "__main__":
    main()
