# The tests import the package from this source tree (no install needed) and the
# library from $FACETRACK_LIBRARY (ctest passes the one just built).
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
