"""documentation/index.html as shipped in the FMU: it describes this interface, and
its worked FMPy example runs."""

import html
import re
import subprocess
import sys
import zipfile
from pathlib import Path


def page(env):
    return (Path(env.unzipdir) / "documentation" / "index.html").read_text(encoding="utf-8")


def test_the_page_lists_every_variable_of_the_model_description(env):
    text = page(env)
    for v in env.md.modelVariables:
        assert f'<tr id="var-{v.name}">' in text, v.name
    assert env.md.guid in text


def test_the_worked_fmpy_examples_run(env, fmu_path, tmp_path):
    """Every Python example of the page (a gait_file, Model Exchange, then the
    worked Co-Simulation example) runs next to the FMU and prints what it says;
    the gait_file example reads the FMU's own Winter swing under the name
    `swingknee gait` would give a trial's second swing."""
    blocks = re.findall(r'<pre><code class="language-python">(.*?)</code></pre>', page(env), re.S)
    assert len(blocks) == 3
    (tmp_path / "SwingKnee.fmu").symlink_to(fmu_path)
    with zipfile.ZipFile(fmu_path) as z:
        (tmp_path / "gait_swing_2.csv").write_bytes(z.read("resources/winter_swing.csv"))
    expected = [("gait_file: peak knee flexion",),
                ("Model Exchange: peak knee flexion",),
                ("MR: peak knee flexion", "hydraulic: peak knee flexion", "inputs:", "estimated:")]
    for block, lines in zip(blocks, expected):
        script = tmp_path / "example.py"
        script.write_text(html.unescape(block), encoding="utf-8")
        done = subprocess.run(
            [sys.executable, str(script)], cwd=tmp_path, capture_output=True, text=True,
            timeout=120,
        )
        print(done.stdout)
        assert done.returncode == 0, done.stderr
        for line in lines:
            assert line in done.stdout
