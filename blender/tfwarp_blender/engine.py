"""The tfwarp Python module, imported from Blender's Python path or, for an add-on linked from
an install prefix (PREFIX/share/tfwarp/blender/tfwarp_blender), from that prefix's Python
folder; and the tfwarp command of the same prefix, for what only the command does yet (the
footfalls-on-beats fit of `tfwarp sync --beats`)."""
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

PREFIX = Path(__file__).resolve().parents[4]

try:
    import tfwarp
except ImportError:
    sys.path.append(str(PREFIX / "lib" / "python3" / "dist-packages"))
    import tfwarp  # noqa: F401


def command():
    """The tfwarp executable: $TFWARP_CLI, the prefix's bin/tfwarp, or the one on PATH."""
    for candidate in (os.environ.get("TFWARP_CLI"), PREFIX / "bin" / "tfwarp", shutil.which("tfwarp")):
        if candidate and Path(candidate).is_file():
            return str(candidate)
    raise ValueError("the tfwarp command (needed to place footfalls on beats) was not found")


def sync_to_beats(motion, soundtrack):
    """`tfwarp sync --beats` of the motion to the sound file: its footfalls on the beats."""
    exe = command()
    with tempfile.TemporaryDirectory(prefix="tfwarp-blender-") as d:
        src, dst = Path(d) / "action.bvh", Path(d) / "fitted.bvh"
        tfwarp.write_bvh(motion, src)
        run = subprocess.run([exe, "sync", str(src), str(dst), "--to", str(soundtrack), "--beats"],
                             capture_output=True, text=True)
        if run.returncode != 0:
            lines = run.stderr.strip().splitlines()
            raise ValueError(lines[-1] if lines else f"tfwarp sync failed ({run.returncode})")
        return tfwarp.read_bvh(dst)
