"""The README's Python example runs as written (on the built-in parking lot for `map.yaml`)."""

import os
import re

import pytest

from conftest import REPO, run_cli


def test_readme_python_example_runs(cli, tmp_path, monkeypatch):
    text = (REPO / "README.md").read_text()
    section = text.split("## From Python", 1)[1]
    code = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    assert "navband.Map.load(\"map.yaml\")" in code
    pytest.importorskip("ray") if not os.environ.get("CI") else None
    os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")
    run_cli(cli, "maps", "--out", str(tmp_path))
    monkeypatch.chdir(tmp_path)
    os.replace(tmp_path / "parking.yaml", tmp_path / "map.yaml")
    env = {}
    exec(compile(code, "README.md", "exec"), env)  # noqa: S102 - the README's own example
    assert env["path"].shape[1] == 3 and len(env["path"]) > 10
    assert env["band"].status in ("ok", "infeasible") and env["band"].poses.shape[1] == 3
    assert len(env["rows"]) == 40 and all(r["scenario"].startswith("random-1-") for r in env["rows"])
    import ray

    ray.shutdown()
