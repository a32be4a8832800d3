"""documentation/index.html as shipped in the FMU: it describes this interface, and
its worked FMPy example runs."""

import html
import re
import subprocess
import sys
from pathlib import Path


def page(env):
    return (Path(env.unzipdir) / "documentation" / "index.html").read_text(encoding="utf-8")


def test_the_page_lists_every_variable_of_the_model_description(env):
    text = page(env)
    for v in env.md.modelVariables:
        assert f'<tr id="var-{v.name}">' in text, v.name
    assert env.md.guid in text


def test_the_worked_fmpy_example_runs(env, fmu_path, tmp_path):
    blocks = re.findall(r'<pre><code class="language-python">(.*?)</code></pre>', page(env), re.S)
    assert len(blocks) == 1
    script = tmp_path / "example.py"
    script.write_text(html.unescape(blocks[0]), encoding="utf-8")
    (tmp_path / "SwingKnee.fmu").symlink_to(fmu_path)
    done = subprocess.run(
        [sys.executable, str(script)], cwd=tmp_path, capture_output=True, text=True, timeout=120
    )
    print(done.stdout)
    assert done.returncode == 0, done.stderr
    for line in ("MR: peak knee flexion", "hydraulic: peak knee flexion", "inputs:", "estimated:"):
        assert line in done.stdout
