"""sph.render on a machine without a display (CI, a batch node): pictures drawn, no false warnings."""
import os
import subprocess
import sys

import pytest

from sph.render import offscreen_available

PROBE = """
import sys
import numpy as np, pyvista as pv
from sph.render import image_stats, render_frame
pts = np.random.default_rng(0).random((200, 3)); pts[:, 2] = 0.0
cloud = pv.PolyData(pts)
cloud.point_data["speed"] = pts[:, 0]
cloud.point_data["kind"] = np.zeros(200, np.int32)
print(image_stats(render_frame(cloud, sys.argv[1], backend="pyvista"))["drawn_fraction"])
"""


@pytest.mark.skipif(not offscreen_available(), reason="VTK cannot render off screen here")
def test_headless_render_draws_without_the_x_server_warning(tmp_path):
    """Without DISPLAY VTK logged "bad X server connection" (a WARN line in every `make verify`) and then
    rendered off screen all the same; the picture is drawn and stderr holds nothing of it."""
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    r = subprocess.run([sys.executable, "-c", PROBE, str(tmp_path / "p.png")], capture_output=True, text=True,
                       env=env, timeout=120)
    assert r.returncode == 0, r.stderr
    assert float(r.stdout.strip()) > 0.05          # points drawn over the white background
    assert "X server" not in r.stderr and "WARN" not in r.stderr, r.stderr
