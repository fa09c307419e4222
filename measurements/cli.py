"""What the command-line tools share: their exit codes, and one line on stderr instead of a traceback.

Exit codes (README, "Exit codes"): 0 success, 1 a gate failed (the runner only), 2 bad usage or a bad
input file, 3 an internal error (a bug: the message says where its traceback was written), 130 interrupted
(Ctrl-C).
"""

from __future__ import annotations

import atexit
import os
import signal
import sys
import tempfile
import threading
import time
import traceback
from collections.abc import Callable
from pathlib import Path
from typing import NoReturn

EXIT_OK, EXIT_GATE_FAILED, EXIT_USAGE, EXIT_INTERNAL, EXIT_INTERRUPTED = 0, 1, 2, 3, 130


def guarded(main: Callable[[], int], prog: str) -> int:
    """``main()``'s exit code; Ctrl-C is one line and 130, an unexpected exception one line and 3 with its
    traceback saved to a log file that the line names."""
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGINT, signal.default_int_handler)  # from here on Ctrl-C is a KeyboardInterrupt
    try:
        return main()
    except KeyboardInterrupt:
        print(f"{prog}: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except Exception as e:  # an internal error: never a traceback on the terminal, never exit 1
        log = _save_traceback(prog)
        first = (str(e).strip().splitlines() or [""])[0][:200]
        print(
            f"{prog}: internal error: {type(e).__name__}: {first} (traceback in {log}; please report it)",
            file=sys.stderr,
        )
        return EXIT_INTERNAL


def exit_with(code: int) -> NoReturn:
    """End the process with ``code`` (a CLI's ``__main__``). After Ctrl-C the exit handlers run (they end worker
    processes and release their semaphores) but the interpreter's teardown, about a second with the simulator
    and renderer loaded, is skipped: the process is gone within a fraction of a second of the key."""
    if code != EXIT_INTERRUPTED:
        sys.exit(code)
    atexit._run_exitfuncs()
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)


def _save_traceback(prog: str) -> Path:
    stem = f"mavfusion-{prog.split()[-1].replace('.', '_')}-{time.strftime('%Y%m%dT%H%M%S')}-{os.getpid()}"
    fd, path = tempfile.mkstemp(prefix=stem + "-", suffix=".log")
    with os.fdopen(fd, "w") as f:
        f.write(traceback.format_exc())
    return Path(path)
