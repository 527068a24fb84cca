#!/usr/bin/env python3
"""The console's HTTP surface (issue 28), against `imp daemon` on the simulated rig: the
Content-Security-Policy and no third-party resources, 4xx JSON errors naming the field,
the size and rate limits, the operator token (a 0600 file; needed to drive; needed for
everything from another address than loopback), the live view's JPEG and the event stream."""
import argparse
import http.client
import json
import os
import re
import socket
import stat
import sys
import time

sys.path.insert(0, os.path.dirname(__file__))
from console_daemon import ConsoleDaemon  # noqa: E402

failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what, file=sys.stderr)


def request(host, port, method, path, body=None, headers=None):
    c = http.client.HTTPConnection(host, port, timeout=10)
    c.request(method, path, body=body, headers=headers or {})
    r = c.getresponse()
    data = r.read()
    c.close()
    return r.status, dict((k.lower(), v) for k, v in r.getheaders()), data


def post(port, body, token=None, content_type="application/json", host="127.0.0.1"):
    headers = {"Content-Type": content_type}
    if token:
        headers["X-IMP-Token"] = token
    return request(host, port, "POST", "/api/request", body if isinstance(body, bytes) else body.encode(), headers)


def error_field(status, data, expected_status, field, what):
    check(status == expected_status, "%s: status %d, expected %d (%r)" % (what, status, expected_status, data[:200]))
    try:
        j = json.loads(data)
    except ValueError:
        check(False, "%s: the body is not JSON: %r" % (what, data[:200]))
        return
    check(j.get("ok") is False and j.get("field") == field, "%s: expected field %r: %r" % (what, field, j))


def pages_and_headers(port, web_root):
    status, headers, body = request("127.0.0.1", port, "GET", "/")
    check(status == 200 and b"IMP console" in body, "GET / serves the console")
    csp = headers.get("content-security-policy", "")
    check("default-src 'none'" in csp and "script-src 'self'" in csp, "CSP header: %r" % csp)
    check(headers.get("x-content-type-options") == "nosniff", "nosniff")
    for name in os.listdir(web_root):
        with open(os.path.join(web_root, name)) as f:
            text = f.read()
        check(not re.search(r"(https?:)?//[a-z0-9.-]+\.[a-z]{2,}", text, re.I), name + ": no third-party resource")
        check("<script>" not in text and " style=" not in text and "onclick" not in text, name + ": nothing inline")
    error_field(*request("127.0.0.1", port, "GET", "/nosuch")[::2], 404, "path", "unknown path")


def chunked_post(port, body):
    """A POST whose body comes as chunks (no Content-Length): status and body of the reply."""
    c = http.client.HTTPConnection("127.0.0.1", port, timeout=10)
    c.putrequest("POST", "/api/request")
    c.putheader("Content-Type", "application/json")
    c.putheader("Transfer-Encoding", "chunked")
    c.endheaders()
    try:
        for at in range(0, len(body), 8192):
            piece = body[at:at + 8192]
            c.send(b"%x\r\n%s\r\n" % (len(piece), piece))
        c.send(b"0\r\n\r\n")
    except OSError:
        pass  # the server may answer and close before the whole body is sent
    r = c.getresponse()
    data = r.read()
    c.close()
    return r.status, data


def linked_video_refused(port, daemon):
    """A session video that is a link (to a file only the daemon's user may read) is not served."""
    session = os.path.join(daemon.out, "studies", "evil", "sessions", "p1")
    os.makedirs(session)
    with open(os.path.join(session, "timeline.jsonl"), "w") as f:
        f.write('{"seq":1,"t":0,"kind":"session_start"}\n')
    secret = os.path.join(daemon.dir, "secret.txt")
    with open(secret, "w") as f:
        f.write("root-only secret")
    os.chmod(secret, 0o600)
    os.symlink(secret, os.path.join(session, "left.webm"))
    status, _, data = request("127.0.0.1", port, "GET", "/api/video?study=evil&participant=p1&file=left.webm")
    check(b"secret" not in data, "a linked video's target is never served: %r" % data[:100])
    error_field(status, data, 404, "file", "a linked video")


def video_ranges(port, daemon):
    """A Range past the end of a video is 416, not a 206 with an underflowed Content-Length
    (issue 30, hostile pass 4, case 16); a last byte past the end is the end."""
    session = os.path.join(daemon.out, "studies", "ranged", "sessions", "p1")
    os.makedirs(session)
    with open(os.path.join(session, "timeline.jsonl"), "w") as f:
        f.write('{"seq":1,"t":0,"kind":"session_start"}\n')
    with open(os.path.join(session, "left.webm"), "wb") as f:
        f.write(bytes(range(100)) * 10)
    path = "/api/video?study=ranged&participant=p1&file=left.webm"
    for past in ("bytes=999999999999-", "bytes=1000-", "bytes=-0"):
        status, headers, data = request("127.0.0.1", port, "GET", path, headers={"Range": past})
        check(headers.get("content-range") == "bytes */1000", "%s: Content-Range %r" % (past, headers.get("content-range")))
        error_field(status, data, 416, "Range", "a range past the end (%s)" % past)
    status, headers, data = request("127.0.0.1", port, "GET", path, headers={"Range": "bytes=10-19"})
    check(status == 206 and data == bytes(range(10, 20)), "bytes=10-19: %d %r" % (status, data[:40]))
    status, headers, data = request("127.0.0.1", port, "GET", path, headers={"Range": "bytes=990-5000"})
    check(status == 206 and data == bytes(range(90, 100)) and headers.get("content-range") == "bytes 990-999/1000",
          "bytes=990-5000: %d %r %r" % (status, headers.get("content-range"), data[:40]))


def bad_requests(port, token):
    error_field(*post(port, "{not json")[::2], 400, "body", "malformed JSON")
    error_field(*post(port, "[1]")[::2], 400, "body", "not an object")
    error_field(*post(port, '{"cmd": "launch"}')[::2], 400, "cmd", "unknown cmd")
    error_field(*post(port, '{"note": "x"}')[::2], 400, "cmd", "no cmd")
    error_field(*post(port, '{"cmd": "mark", "note": 3}')[::2], 400, "note", "a number as note")
    error_field(*post(port, '{"cmd": "mark", "colour": "red"}')[::2], 400, "colour", "unknown field")
    error_field(*post(port, '{"cmd": "answer", "questionnaire": "q", "item": "i"}')[::2], 400, "value", "missing value")
    error_field(*post(port, '{"cmd": "status"}', content_type="text/plain")[::2], 415, "Content-Type", "form type")
    error_field(*post(port, b'{"cmd": "mark", "note": "' + b"x" * 20000 + b'"}')[::2], 413, "body", "over 16 KiB")
    # Issue 30, second pass: a chunked body went past the size limit; a NUL hid a second
    # request; application/jsonp passed for JSON.
    error_field(*chunked_post(port, b'{"cmd": "mark", "note": "' + b"y" * 40000 + b'"}'), 411, "Transfer-Encoding", "a chunked body")
    error_field(*post(port, b'{"cmd": "mark", "note": "x"}\0{"cmd": "mark", "note": "z"}')[::2], 400, "body", "a NUL byte")
    error_field(*post(port, '{"cmd": "status"}', content_type="application/jsonp")[::2], 415, "Content-Type", "jsonp")
    error_field(*request("127.0.0.1", port, "GET", "/api/session?study=..&participant=x")[::2], 400, "study", "a path as study")
    error_field(*post(port, '{"cmd": "next-task"}')[::2], 403, "X-IMP-Token", "next-task without the token")
    error_field(*post(port, '{"cmd": "shutdown"}', token="0" * 32)[::2], 403, "X-IMP-Token", "a wrong token")
    status, _, data = post(port, '{"cmd": "next-task"}', token=token)
    check(status == 409 and b"no study session is running" in data, "the daemon's refusal as it gave it: %r" % data)
    status, _, data = post(port, '{"cmd": "status"}')
    check(status == 200 and json.loads(data)["ok"], "an observer reads the status")


def token_file(daemon):
    mode = stat.S_IMODE(os.stat(daemon.token_file).st_mode)
    check(mode == 0o600, "the token file is 0600, not %o" % mode)
    check(re.fullmatch(r"[0-9a-f]{32}", daemon.token) is not None, "the token is 32 hex digits")
    with open(os.path.join(daemon.out, "console.json")) as f:
        check(daemon.token not in f.read(), "the token is in no URL")


def rate_limit(port):
    statuses = [request("127.0.0.1", port, "GET", "/api/whoami")[0] for _ in range(200)]
    check(429 in statuses, "200 requests at once meet the rate limit")
    time.sleep(2.5)  # the bucket refills
    check(request("127.0.0.1", port, "GET", "/api/whoami")[0] == 200, "the limit lets requests through again")


def live_and_events(port):
    status, headers, body = request("127.0.0.1", port, "GET", "/api/live.jpg")
    check(status == 200 and headers.get("content-type") == "image/jpeg" and body[:2] == b"\xff\xd8", "a live JPEG")
    c = http.client.HTTPConnection("127.0.0.1", port, timeout=10)
    c.request("GET", "/api/events")
    r = c.getresponse()
    check(r.status == 200 and r.getheader("Content-Type", "").startswith("text/event-stream"), "an event stream")
    check(b"event: session" in r.fp.readline() + r.fp.readline() + r.fp.readline(), "it starts with the session")
    c.close()


def outside_address():
    """An address of this machine that is not loopback, or None."""
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    try:
        s.connect(("10.255.255.255", 1))
        address = s.getsockname()[0]
    except OSError:
        return None
    finally:
        s.close()
    return None if address.startswith("127.") else address


def other_host(args):
    address = outside_address()
    if address is None:
        print("no address but loopback here: the other-host check is skipped")
        return
    daemon = ConsoleDaemon(args.imp, args.config_dir, console="0.0.0.0:0", name="http_any")
    try:
        port = int(daemon.url.rsplit(":", 1)[1].strip("/"))
        error_field(*request(address, port, "GET", "/api/status")[::2], 401, "X-IMP-Token", "another host, no token")
        status, _, _ = request(address, port, "GET", "/api/status", headers={"X-IMP-Token": daemon.token})
        check(status == 200, "another host with the token: %d" % status)
        check(request("127.0.0.1", port, "GET", "/api/status")[0] == 200, "loopback without the token")
    finally:
        daemon.stop()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--imp", required=True)
    ap.add_argument("--config-dir", required=True)
    ap.add_argument("--web-root", required=True)
    args = ap.parse_args()
    daemon = ConsoleDaemon(args.imp, args.config_dir, name="http")
    try:
        port = int(daemon.url.rsplit(":", 1)[1].strip("/"))
        pages_and_headers(port, args.web_root)
        bad_requests(port, daemon.token)
        linked_video_refused(port, daemon)
        video_ranges(port, daemon)
        token_file(daemon)
        live_and_events(port)
        rate_limit(port)
    finally:
        if failures:
            print(daemon.daemon_log(), file=sys.stderr)
        daemon.stop()
    other_host(args)
    if failures:
        sys.exit("%d console HTTP checks failed" % len(failures))
    print("console HTTP test: ok")


if __name__ == "__main__":
    main()
