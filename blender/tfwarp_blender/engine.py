"""The tfwarp Python module, imported from Blender's Python path or, for an add-on linked from
an install prefix (PREFIX/share/tfwarp/blender/tfwarp_blender), from that prefix's Python folder."""
import sys
from pathlib import Path

try:
    import tfwarp
except ImportError:
    prefix = Path(__file__).resolve().parents[4]
    sys.path.append(str(prefix / "lib" / "python3" / "dist-packages"))
    import tfwarp  # noqa: F401
