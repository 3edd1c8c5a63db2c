"""What the side-by-side peer scripts share: where the toolkit binary and ImageMagick are, and the
ImageMagick policy that lifts Debian's 256 MiB memory cap (so a 4096x4096 image is not pushed to a
disk cache and timed unfairly)."""

import os
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
CONVERT = "/usr/bin/convert"  # Debian's ImageMagick 6, not a stand-in earlier on PATH.

POLICY = """<?xml version="1.0" encoding="UTF-8"?>
<policymap>
  <policy domain="resource" name="memory" value="4GiB"/>
  <policy domain="resource" name="map" value="8GiB"/>
  <policy domain="resource" name="area" value="1GP"/>
  <policy domain="resource" name="disk" value="16GiB"/>
</policymap>
"""


def toolkit_path(arg):
    """The binary given, or the release build of this checkout (honouring CARGO_TARGET_DIR)."""
    if arg:
        return Path(arg)
    target = os.environ.get("CARGO_TARGET_DIR")
    return (Path(target) if target else REPO / "target") / "release" / "toolkit"
