#!/usr/bin/env python3
"""The console in a real browser (issue 28): Debian's chromium, headless, through
chromium-driver and python3-selenium, against `imp daemon` on the simulated rig.

The operator opens the console, gives the token, starts a session, starts the next task,
puts a mark of a type with a note, corrects the note, answers an item and stops; a second
page without the token sees the same timeline, may mark, but cannot drive the session. The
timeline file must hold each line in order and the page must have shown each. A screenshot
is kept as an artefact (--artefacts DIR/console_browser.png)."""
import argparse
import os
import sys
import time

sys.path.insert(0, os.path.dirname(__file__))
from console_daemon import ConsoleDaemon  # noqa: E402

from selenium import webdriver  # noqa: E402
from selenium.webdriver.chrome.service import Service  # noqa: E402
from selenium.webdriver.common.by import By  # noqa: E402
from selenium.webdriver.support.ui import Select, WebDriverWait  # noqa: E402


def browser():
    options = webdriver.ChromeOptions()
    for arg in ("--headless", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--window-size=1280,1600"):
        options.add_argument(arg)
    options.binary_location = "/usr/bin/chromium"
    return webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=options)


def wait_for(driver, what, predicate, seconds=30):
    try:
        return WebDriverWait(driver, seconds, poll_frequency=0.1).until(lambda d: predicate(d))
    except Exception:
        raise AssertionError("waited %d s for %s; page message: %r" % (seconds, what, message(driver)))


def message(driver):
    return driver.find_element(By.ID, "message").text


def timeline_items(driver):
    # One round trip for the whole list: a WebDriver call per line is slower than the session.
    return [tuple(x) for x in driver.execute_script(
        "return [...document.querySelectorAll('#timeline li')].map(li => [li.dataset.kind, li.textContent]);")]


def has_line(driver, kind, text=""):
    return any(k == kind and text in t for k, t in timeline_items(driver))


def click(driver, element_id):
    driver.find_element(By.ID, element_id).click()


def operator_setup(page, daemon):
    page.get(daemon.url)
    wait_for(page, "the study's groups", lambda d: len(Select(d.find_element(By.ID, "group")).options) > 0)
    page.find_element(By.ID, "token").send_keys(daemon.token)
    click(page, "use-token")
    wait_for(page, "the operator role", lambda d: d.find_element(By.ID, "role").text == "operator")
    page.find_element(By.ID, "participant").send_keys("A01")
    Select(page.find_element(By.ID, "group")).select_by_value("A")
    click(page, "start")
    wait_for(page, "session_start on the page", lambda d: has_line(d, "session_start"))
    click(page, "next")
    wait_for(page, "task_start on the page", lambda d: has_line(d, "task_start"))
    assert page.find_element(By.ID, "task-instruction").text, "the task's instruction is shown"
    # The daemon's verdict on the success condition, as of its last frame: the participant
    # has done nothing yet, so it cannot hold.
    wait_for(page, "the success condition's verdict", lambda d: d.find_element(By.ID, "task-success").text in ("no", "waiting"))
    condition = page.find_element(By.ID, "task-condition").text
    assert condition not in ("", "-", "none"), "the task's condition is shown: %r" % condition
    assert "=" in page.find_element(By.ID, "task-states").text, "the states the condition reads are shown"


def observer_cannot_drive(observer, daemon):
    observer.get(daemon.url)
    wait_for(observer, "the observer's view of the same timeline", lambda d: has_line(d, "task_start"))
    assert observer.find_element(By.ID, "role").text == "observer"
    before = len(daemon.timeline("A01"))
    for button in ("next", "abort", "stop"):
        click(observer, button)
        wait_for(observer, "the refusal of " + button, lambda d: "only the operator" in message(d))
        observer.execute_script("document.getElementById('message').textContent = ''")
    time.sleep(0.5)
    kinds = [line["kind"] for line in daemon.timeline("A01")[before:]]
    assert "operator" not in kinds and "task_end" not in kinds, "an observer drove the session: %r" % kinds
    observer.find_element(By.ID, "mark-note").send_keys("observer: frowns")
    click(observer, "put-mark")
    wait_for(observer, "the observer's mark", lambda d: has_line(d, "mark", "observer: frowns"))


def operator_marks_answers_stops(page):
    click(page, "marker-slip")
    page.find_element(By.ID, "mark-note").send_keys("pressed light, meant grill")
    click(page, "put-mark")
    wait_for(page, "the typed mark", lambda d: has_line(d, "mark", "slip"))
    mark = [li for li in page.find_elements(By.CSS_SELECTOR, "#timeline li.mark") if "slip" in li.text][-1]
    editor = mark.find_element(By.CSS_SELECTOR, "input.mark-edit")
    editor.click()  # focused: the page stops following the newest line while the note is corrected
    editor.clear()
    editor.send_keys("pressed light twice, meant grill")
    mark.find_element(By.CSS_SELECTOR, "button.mark-save").click()
    wait_for(page, "the note's correction", lambda d: has_line(d, "mark_note", "twice"))
    page.find_element(By.CSS_SELECTOR, "input[name='q-satisfaction-easiness'][value='4']").click()
    wait_for(page, "the answer", lambda d: has_line(d, "answer", "easiness"))
    click(page, "stop")
    wait_for(page, "session_end on the page", lambda d: has_line(d, "session_end"))
    click(page, "start")  # A01 again: refused, with the daemon's reason on the page
    wait_for(page, "the duplicate's refusal", lambda d: "already has a session" in message(d))


def check_timeline(daemon, page):
    lines = daemon.timeline("A01")
    expected = [("session_start", lambda l: True), ("task_start", lambda l: True),
                ("mark", lambda l: l.get("type") == "slip" and l.get("severity") == 2 and "meant grill" in l["note"]),
                ("mark_note", lambda l: "twice" in l["note"]),
                ("answer", lambda l: l["item"] == "easiness" and l["value"] == 4),
                ("session_end", lambda l: True)]
    at = 0
    slip = None
    for line in lines:
        if at < len(expected) and line["kind"] == expected[at][0] and expected[at][1](line):
            if line["kind"] == "mark":
                slip = line["mark"]
            if line["kind"] == "mark_note":
                assert line["mark"] == slip, "the correction names the mark it corrects: %r" % line
            at += 1
    assert at == len(expected), "timeline lacks %s in order: %r" % (expected[at][0], [l["kind"] for l in lines])
    marks = [l for l in lines if l["kind"] == "mark" and "meant grill" in l["note"]]
    assert marks and marks[0]["note"] == "pressed light, meant grill", "the mark's note is never rewritten"
    shown = [k for k, _ in timeline_items(page)]
    file_kinds = [l["kind"] for l in lines]
    assert shown == file_kinds, "the page showed %r, the file has %r" % (shown, file_kinds)


def session_video_plays(page, daemon):
    """After the session: its page plays the eyes' WebM in the browser, and a task start in
    the list seeks the video to it."""
    page.get(daemon.url + "sessions.html")
    link = WebDriverWait(page, 30).until(lambda d: d.find_element(By.LINK_TEXT, "oven-usability / A01"))
    link.click()
    wait_for(page, "a video element per eye", lambda d: len(d.find_elements(By.CSS_SELECTOR, "#videos video")) == 2)
    state = "const v = document.querySelector('#videos video'); return [v.readyState, v.duration, v.videoWidth, v.error && v.error.code];"
    wait_for(page, "the video decoded", lambda d: d.execute_script(state)[0] >= 2, seconds=30)
    ready, duration, width, error = page.execute_script(state)
    assert error is None and width > 0, "the browser decodes the session video: %r" % [ready, duration, width, error]
    starts = [li for li in page.find_elements(By.CSS_SELECTOR, "#events li.task_start")]
    assert starts, "the session page lists the task start"
    t = float(starts[0].text.split()[0])
    starts[0].click()
    where = "return [...document.querySelectorAll('#videos video')].map(v => v.currentTime);"
    wait_for(page, "both eyes' videos seeked to the task start", lambda d: all(abs(x - t) < 1.0 for x in d.execute_script(where)))
    return duration


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--imp", required=True)
    ap.add_argument("--config-dir", required=True)
    ap.add_argument("--artefacts", required=True)
    args = ap.parse_args()
    daemon = ConsoleDaemon(args.imp, args.config_dir, name="browser", render=True)
    operator = observer = None
    try:
        operator, observer = browser(), browser()
        operator_setup(operator, daemon)
        observer_cannot_drive(observer, daemon)
        operator_marks_answers_stops(operator)
        time.sleep(0.3)
        check_timeline(daemon, operator)
        os.makedirs(args.artefacts, exist_ok=True)
        shot = os.path.join(args.artefacts, "console_browser.png")
        operator.save_screenshot(shot)
        print("screenshot:", shot)
        duration = session_video_plays(observer, daemon)
        observer.save_screenshot(os.path.join(args.artefacts, "console_session_page.png"))
        print("session video plays in the browser, %.1f s" % duration)
    except Exception:
        print(daemon.daemon_log(), file=sys.stderr)
        raise
    finally:
        for b in (operator, observer):
            if b is not None:
                b.quit()
        daemon.stop()
    print("console browser test: ok")


if __name__ == "__main__":
    main()
