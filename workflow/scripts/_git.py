"""The study's git commit (no dependencies: imported at parse time by workflow/rules/common.smk)."""
import subprocess


def resolve_git_commit() -> str:
    """``git rev-parse HEAD`` (+dirty when tracked files changed), or 'unknown' without git."""
    try:
        out = subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True, text=True, check=True)
        commit = out.stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True).stdout.strip()
        return commit + ("+dirty" if dirty else "")
    except Exception:
        return "unknown"
