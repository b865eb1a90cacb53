"""`python -m it2lab ...` is `it2 ...`: how one tool runs another in the
same interpreter."""
import sys

from it2lab.cli import main

sys.exit(main())
