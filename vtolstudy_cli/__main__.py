"""python -m vtolstudy_cli: the vtolstudy command."""
import sys

from vtolstudy_cli import main

sys.exit(main())
