"""Send a job's logging, warnings and any traceback to its Snakemake log file."""

from __future__ import annotations

import contextlib
import logging
import sys
from collections.abc import Iterator


@contextlib.contextmanager
def job_log(path: str) -> Iterator[logging.Logger]:
    logging.basicConfig(filename=path, filemode="w", level=logging.INFO, format="%(asctime)s %(levelname)s %(message)s", force=True)
    logging.captureWarnings(True)
    logger = logging.getLogger("drlbench")
    try:
        yield logger
    except BaseException:
        logger.exception("job failed")
        raise
    finally:
        logging.shutdown()
        sys.stdout.flush()


class RunLog(logging.LoggerAdapter):
    """Every line names the run it is about."""

    def process(self, msg, kwargs):
        return f"run {self.extra['run']}: {msg}", kwargs
