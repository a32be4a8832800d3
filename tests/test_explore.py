"""`swingknee explore` in a real browser: headless Chromium (Debian's `chromium`
and `chromium-driver` packages) driven by selenium. Starts the explorer on a free
port, moves a slider, checks the plot and the metrics against a direct GET of the
JSON endpoint, checks that the text a user reads (the metrics table and the
verdict with its reason) is those numbers at the page's precision for an
acceptable and two unacceptable swings, measures the time from slider to redrawn
plot, and saves a
screenshot to target/explore.png; with SWINGKNEE_UPDATE_SCREENSHOT=1 it writes
docs/explore.png (the README's picture) instead, so that a test run does not
change a committed file."""

import ast
import json
import os
import queue
import shutil
import statistics
import subprocess
import threading
import time
import urllib.error
import urllib.parse
import urllib.request
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
CHROMIUM = Path("/usr/bin/chromium")
CHROMEDRIVER = Path("/usr/bin/chromedriver")
INSTALL = (
    "dpkg -s chromium chromium-driver >/dev/null 2>&1 || "
    "(apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium chromium-driver)"
)
# The fit of docs/study.md, as a previous `swingknee fit` would leave it.
FIT = {"c_o": 923.42164, "f_c": 0.0, "f_o": -97.043426}


def _require_browser():
    missing = [str(p) for p in (CHROMIUM, CHROMEDRIVER) if not (p.exists() or shutil.which(p.name))]
    if missing:
        pytest.fail(
            f"the browser test needs {' and '.join(missing)} (Debian packages chromium, "
            f"chromium-driver); install them with:\n    {INSTALL}",
            pytrace=False,
        )


@pytest.fixture(scope="module")
def explorer(fmu_path, tmp_path_factory):
    """A running `swingknee explore --port 0`: (base URL, its --out folder)."""
    out = tmp_path_factory.mktemp("explore-out")
    (out / "fit.json").write_text(json.dumps({"fits": [{"damper": "mr", "parameters": FIT}]}))
    command = [
        "cargo", "run", "--release", "-q", "-p", "swingknee-driver", "--",
        "--fmu", fmu_path, "--out", str(out), "explore", "--port", "0",
    ]
    proc = subprocess.Popen(command, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    lines = queue.Queue()
    threading.Thread(target=lambda: [lines.put(l) for l in proc.stdout], daemon=True).start()
    try:
        try:
            line = lines.get(timeout=1200)  # the first `cargo run --release` may compile
        except queue.Empty:
            pytest.fail("swingknee explore printed no URL within 20 min", pytrace=False)
        if "http://" not in line:
            proc.kill()
            pytest.fail(f"no URL in {line!r}; stderr: {proc.stderr.read()}", pytrace=False)
        url = line[line.index("http://"):].split()[0]
        yield url, out
    finally:
        proc.kill()
        proc.wait()


def _get(url):
    try:
        with urllib.request.urlopen(url, timeout=30) as r:
            return r.status, json.loads(r.read())
    except urllib.error.HTTPError as e:
        return e.code, json.loads(e.read())


@pytest.fixture(scope="module")
def browser():
    _require_browser()
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    options.binary_location = str(CHROMIUM)
    for flag in ("--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update",
                 "--disable-sync", "--window-size=1400,980", "--force-device-scale-factor=1"):
        options.add_argument(flag)
    import tempfile
    profile = tempfile.mkdtemp(prefix="swingknee-chromium-")
    options.add_argument(f"--user-data-dir={profile}")
    driver = webdriver.Chrome(service=Service(str(CHROMEDRIVER)), options=options)
    driver.set_script_timeout(30)
    try:
        yield driver
    finally:
        driver.quit()
        shutil.rmtree(profile, ignore_errors=True)


def _wait(driver, script, timeout=20.0):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        value = driver.execute_script(script)
        if value:
            return value
        time.sleep(0.01)
    raise AssertionError(f"timed out waiting for: {script}\nlast error: "
                         f"{driver.execute_script('return window.explore && window.explore.lastError')}")


MOVE = """
const [id, value] = arguments;
const el = document.getElementById(id);
el.value = value;
el.dispatchEvent(new Event('input', {bubbles: true}));
return window.explore.inputSeq;
"""


def _move(driver, element, value):
    """Sets a control, fires its input event, waits for the swing to be painted."""
    seq = driver.execute_script(MOVE, element, str(value))
    _wait(driver, f"return window.explore.paintedSeq >= {seq} || (window.explore.lastError && window.explore.lastError.seq >= {seq})")
    return seq


def _table(driver):
    return driver.execute_script(
        "return Object.fromEntries([...document.querySelectorAll('#metrics td[id]')]"
        ".map(td => [td.id.slice(2), JSON.parse(td.dataset.value)]))")


# The metrics table as page.js writes it: label, key of `metrics` in the JSON
# answer, and digits shown ("e": toExponential(3)); the first three rows also
# show the normal gait's value from /api/config.
ROWS = [
    ("Peak flexion (deg)", "max_flexion_deg", 2),
    ("Time to full extension (s)", "swing_duration_s", 3),
    ("Shank velocity at 0.3 s (rad/s)", "shank_velocity_at_0_3_s_rad_s", 3),
    ("RMS error (deg)", "rms_error_deg", 3),
    ("Mean absolute error (deg)", "mean_abs_error_deg", 3),
    ("Objective R, Eq. (6) (rad\u00b2 s)", "objective", "e"),
    ("Shank velocity at full extension (rad/s)", "shank_velocity_at_extension_rad_s", 2),
    ("Peak extension-stop force (N)", "peak_stop_force_n", 1),
]
NORMAL_ROWS = 3


def _shown(value, digits):
    """`value` as JavaScript's toFixed(digits) / toExponential(3) writes it ("none"
    for null). Both round the exact binary value, as Python's format does; they
    could differ only on an exact binary tie, which a simulated metric is not."""
    if value is None:
        return "none"
    if digits == "e":
        mantissa, exponent = f"{value:.3e}".split("e")
        return f"{mantissa}e{int(exponent):+d}"
    return f"{value:.{digits}f}"


def _reason(metrics, heel_contact, rule):
    """The first rule of docs/study.md's acceptable swing that `metrics` fails, in
    the words of driver/src/evidence/robustness/mod.rs (None: acceptable); written here from the
    documented rule, not taken from the server's answer, so that the reason the
    page shows is checked and not merely copied."""
    t, v = metrics["swing_duration_s"], metrics["shank_velocity_at_extension_rad_s"]
    assert rule["heel_contact_margin"] == 0.0  # the explorer judges with the default
    if t is None or v is None:
        return f"no full extension by heel contact ({heel_contact:.3f} s)"
    if t > heel_contact:
        return f"full extension at {t:.3f} s, after heel contact"
    low, high = rule["flexion_band"]
    if not low <= metrics["max_flexion_deg"] <= high:
        return f"peak flexion {metrics['max_flexion_deg']:.1f} deg outside {low:.0f}-{high:.0f} deg"
    if abs(v) > rule["max_impact_velocity"]:
        return f"impact at {abs(v):.2f} rad/s > {rule['max_impact_velocity']:.1f} rad/s"
    return None


def _page_text(driver):
    """What a user reads: the metrics table's rows (rendered text of each cell),
    the verdict box, and whether the error box is shown."""
    rows = driver.execute_script(
        "return [...document.querySelectorAll('#metrics tbody tr')]"
        ".map(tr => [...tr.cells].map(td => td.innerText))")
    return rows, driver.find_element("id", "verdict").text, driver.find_element("id", "error").is_displayed()


def _check_page_shows(driver, url, config, mr, expect):
    """The page's text is the API's answer for the MR damper at `mr` on Winter's
    unscaled thigh, and its verdict is `expect`: "acceptable" or the start of the
    reason."""
    query = urllib.parse.urlencode({"damper": "mr", **mr, "convention": "physical",
                                    "source": "winter", "amplitude": 1, "frequency": 1})
    status, direct = _get(url + "api/simulate?" + query)
    assert status == 200, direct
    rows, verdict, error_shown = _page_text(driver)
    assert not error_shown
    metrics, normal = direct["metrics"], config["normal_metrics"]
    expected_rows = [
        [label, _shown(metrics[key], digits), _shown(normal[key], digits) if i < NORMAL_ROWS else "-"]
        for i, (label, key, digits) in enumerate(ROWS)
    ]
    assert rows == expected_rows

    rule = config["acceptance"]
    heel_contact = direct["heel_contact_s"]
    assert abs(heel_contact - 0.3861) < 1e-9  # Winter's heel contact, unscaled
    reason = _reason(metrics, heel_contact, rule)
    assert direct["reason"] == reason and direct["acceptable"] == (reason is None)
    low, high = rule["flexion_band"]
    stated = (f"Rule: full extension before heel contact ({heel_contact:.3f} s), peak flexion "
              f"{low:g}-{high:g} deg, impact at most {rule['max_impact_velocity']:g} rad/s.")
    if expect == "acceptable":
        assert reason is None, reason
        assert verdict == "Acceptable swing\n" + stated
    else:
        assert reason is not None and reason.startswith(expect), reason
        assert verdict == f"Not acceptable\n{reason}. {stated}"


def test_page_text_is_the_api_answer(explorer, browser):
    url, _ = explorer
    driver = browser
    driver.get(url)
    _wait(driver, "return window.explore && window.explore.paintedSeq >= 1")
    status, config = _get(url + "api/config")
    assert status == 200
    assert config["acceptance"] == {"flexion_band": [45.0, 75.0], "max_impact_velocity": 6.0,
                                    "heel_contact_margin": 0.0}
    # The page opens on Table 2, whose MR damper hits the stop at 8.6 rad/s.
    table_2 = {"c_o": 169.845, "f_c": 2.124, "f_o": -153.12}
    _check_page_shows(driver, url, config, table_2, "impact at ")
    # The c_o slider moved: softer, still too hard an impact.
    _move(driver, "p0-range", 600)
    _check_page_shows(driver, url, config, {**table_2, "c_o": 600}, "impact at ")
    # The three values typed: the fit of docs/study.md, acceptable.
    for i, name in enumerate(FIT):
        _move(driver, f"p{i}-value", FIT[name])
    _check_page_shows(driver, url, config, FIT, "acceptable")
    # No damper at all: the knee never comes back (the metrics of the return
    # to full extension read "none").
    for i in range(3):
        _move(driver, f"p{i}-value", 0)
    _check_page_shows(driver, url, config, {"c_o": 0, "f_c": 0, "f_o": 0}, "no full extension by heel contact")
    rows, _, _ = _page_text(driver)
    assert rows[1][1] == "none" and rows[6][1] == "none"


CHANGE = """
const [id, value] = arguments;
const el = document.getElementById(id);
el.value = value;
el.dispatchEvent(new Event('change', {bubbles: true}));
return window.explore.inputSeq;
"""


def _change(driver, element, value):
    """Sets a select or a number field, fires its change event, waits for the
    swing to be painted."""
    seq = driver.execute_script(CHANGE, element, str(value))
    _wait(driver, f"return window.explore.paintedSeq >= {seq} || (window.explore.lastError && window.explore.lastError.seq >= {seq})")


def test_the_controller_switch_commands_the_mr_damper(explorer, browser):
    """Switched on, the phase law (SwingController.fmu, coupled by the server)
    commands the MR damper: the page asks for it, shows the API's answer for
    that query (a swing that differs from the uncommanded one), says so in the
    plot's title, and a gain typed in goes along."""
    url, _ = explorer
    driver = browser
    driver.get(url)
    _wait(driver, "return window.explore && window.explore.paintedSeq >= 1")
    off = driver.execute_script("return window.explore.lastResult")
    assert off["controller"] == "off"
    assert driver.find_element("id", "gains").is_displayed() is False
    _change(driver, "controller", "phase")
    state = driver.execute_script("return window.explore")
    query = dict(urllib.parse.parse_qsl(state["lastQuery"]))
    assert query["controller"] == "phase" and query["flexion_gain"] == "5"
    status, direct = _get(url + "api/simulate?" + state["lastQuery"])
    assert status == 200 and direct["controller"] == "phase"
    assert state["lastResult"]["knee_deg"] == direct["knee_deg"]
    assert direct["knee_deg"] != off["knee_deg"]
    rows, _, error_shown = _page_text(driver)
    assert not error_shown
    assert rows[0][1] == _shown(direct["metrics"]["max_flexion_deg"], 2)
    _change(driver, "gain-flexion_gain", "40")
    query = dict(urllib.parse.parse_qsl(driver.execute_script("return window.explore.lastQuery")))
    assert query["flexion_gain"] == "40"
    stiffer = driver.execute_script("return window.explore.lastResult")
    assert max(stiffer["knee_deg"]) < max(direct["knee_deg"]), "more flexion damping, less flexion"
    # The hydraulic damper has no field: the switch is off and disabled.
    _change(driver, "damper", "hydraulic")
    assert driver.execute_script("return document.getElementById('controller').disabled")
    assert driver.execute_script("return window.explore.lastResult")["controller"] == "off"


def test_explorer_in_chromium(explorer, browser, capsys):
    url, _ = explorer
    driver = browser
    driver.get(url)
    _wait(driver, "return window.explore && window.explore.paintedSeq >= 1")
    first = driver.execute_script("return window.explore.lastResult")
    canvas_before = driver.execute_script("return document.getElementById('knee-plot').toDataURL()")
    assert first["damper"] == "mr" and first["parameters"]["c_o"] == 169.845  # Table 2 to start

    # Move the c_o slider: the plot and the metrics become the server's values.
    _move(driver, "p0-range", 600)
    state = driver.execute_script("return window.explore")
    result = state["lastResult"]
    assert result["parameters"]["c_o"] == 600.0
    status, direct = _get(url + "api/simulate?" + state["lastQuery"])
    assert status == 200
    assert result["knee_deg"] == direct["knee_deg"]
    assert result["damper_force"] == direct["damper_force"]
    assert result["metrics"] == direct["metrics"]
    assert result["knee_deg"] != first["knee_deg"]
    table = _table(driver)
    assert table == {k: direct["metrics"][k] for k in table}
    assert len(table) == 8
    assert driver.execute_script("return document.getElementById('verdict').dataset.acceptable") == \
        str(direct["acceptable"]).lower()
    assert driver.execute_script("return document.getElementById('knee-plot').toDataURL()") != canvas_before

    # Slider -> redrawn plot, over many moves.
    drawn, painted = [], []
    for i in range(30):
        _move(driver, "p0-range", 200 + 20 * i)
        drawn.append(driver.execute_script("return window.explore.lastLatencyMs"))
        painted.append(driver.execute_script("return window.explore.lastPaintLatencyMs"))
    with capsys.disabled():
        print(f"\nexplore: slider -> plot redrawn: median {statistics.median(drawn):.1f} ms, "
              f"max {max(drawn):.1f} ms; -> next frame painted: median {statistics.median(painted):.1f} ms, "
              f"max {max(painted):.1f} ms (30 moves)")
    assert statistics.median(painted) < 100, painted

    # Bad values: a clear message, the last plot kept, and recovery.
    draws = driver.execute_script("return window.explore.draws")
    _move(driver, "p0-value", "1e12")
    error = driver.find_element("id", "error")
    assert error.is_displayed() and "out of range" in error.text, error.text
    assert driver.execute_script("return window.explore.draws") == draws
    assert driver.execute_script("return window.explore.lastResult") is not None
    _move(driver, "p0-value", "")
    assert "not a number" in driver.find_element("id", "error").text
    _move(driver, "p0-value", "300")
    assert not driver.find_element("id", "error").is_displayed()
    assert driver.execute_script("return window.explore.lastResult.parameters.c_o") == 300.0

    # Widen: the slider's range doubles about its centre (c_o stays >= 0).
    driver.find_element("id", "widen").click()
    assert float(driver.execute_script("return document.getElementById('p0-range').min")) == 0.0
    assert float(driver.execute_script("return document.getElementById('p0-range').max")) == 1500.0
    assert float(driver.execute_script("return document.getElementById('p2-range').min")) == -575.0

    # Table 2, the last fit, and the copy buttons.
    def clicked(button):
        seq = driver.execute_script("return window.explore.inputSeq")
        driver.find_element("id", button).click()
        _wait(driver, f"return window.explore.paintedSeq > {seq}")
        return driver.execute_script("return window.explore.lastResult")

    assert clicked("load-table2")["parameters"] == {"c_o": 169.845, "f_c": 2.124, "f_o": -153.12}
    fit = clicked("load-fit")
    assert fit["parameters"] == FIT
    assert fit["acceptable"] is True, fit["reason"]
    driver.find_element("id", "copy-cli").click()
    cli = driver.find_element("id", "copied").get_attribute("value")
    assert cli == "swingknee evaluate --damper mr --mr c_o=923.42164,f_c=0,f_o=-97.043426"
    driver.find_element("id", "copy-fmpy").click()
    start = ast.literal_eval(driver.find_element("id", "copied").get_attribute("value"))
    assert start == {"thigh_source": 2, "damper": 1, "force_convention": 1,
                     "amplitude_scale": 1.0, "frequency_scale": 1.0, **FIT}

    # The hydraulic damper and the Eq. (7) thigh with scaling.
    driver.execute_script("const s = document.getElementById('damper'); s.value = 'hydraulic';"
                          "s.dispatchEvent(new Event('change'));")
    _wait(driver, "return window.explore.lastResult.damper === 'hydraulic'")
    assert driver.find_element("css selector", "label[for=p0-value] .name").text == "K"
    driver.execute_script("const s = document.getElementById('source'); s.value = 'harmonic';"
                          "s.dispatchEvent(new Event('change'));")
    _wait(driver, "return window.explore.lastResult.source === 'harmonic'")
    _move(driver, "frequency-range", "0.85")
    r = driver.execute_script("return window.explore.lastResult")
    assert r["frequency"] == 0.85 and abs(r["heel_contact_s"] - 0.3861 / 0.85) < 1e-3

    # The screenshot of the README: the fitted MR damper on Winter's thigh.
    driver.execute_script("const s = document.getElementById('damper'); s.value = 'mr';"
                          "s.dispatchEvent(new Event('change'));")
    driver.execute_script("const s = document.getElementById('source'); s.value = 'winter';"
                          "s.dispatchEvent(new Event('change'));")
    _move(driver, "frequency-range", "1")
    clicked("load-fit")
    driver.find_element("id", "reset-bounds").click()
    driver.find_element("id", "copy-cli").click()
    height = driver.execute_script("return document.documentElement.scrollHeight")
    driver.execute_cdp_cmd("Emulation.setDeviceMetricsOverride",
                           {"width": 1400, "height": height, "deviceScaleFactor": 1, "mobile": False})
    time.sleep(0.3)  # the resize redraws the plots at the new width
    assert driver.execute_script("return window.explore.lastResult.source") == "winter"
    folder = "docs" if os.environ.get("SWINGKNEE_UPDATE_SCREENSHOT") == "1" else "target"
    screenshot = ROOT / folder / "explore.png"
    driver.save_screenshot(str(screenshot))
    assert screenshot.stat().st_size > 10_000
