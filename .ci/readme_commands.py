"""Print one of the two command lines of README.md's Quickstart block: `study` or `test`."""
import re
import sys
from pathlib import Path

text = Path(__file__).resolve().parent.parent.joinpath("README.md").read_text()
quick = text.split("## Quickstart", 1)[1]
block = re.search(r"```[a-z]*\n(.*?)```", quick, re.S).group(1)
lines = [ln for ln in block.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
if len(lines) != 2:
    sys.exit(f"README Quickstart block must hold exactly two command lines, found {len(lines)}")
print(lines[0] if sys.argv[1] == "study" else lines[1])
