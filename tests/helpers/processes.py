"""The environment of the ``ridecontrol`` and ``dask`` child processes the integration tests start."""

import os

from helpers.paths import SRC


def child_env() -> dict[str, str]:
    """This process's environment with the source tree first on PYTHONPATH, one BLAS thread, no GUI, unbuffered.

    Returns
    -------
    dict of str to str
        The environment of a child process.
    """
    env = dict(os.environ)
    env["PYTHONPATH"] = str(SRC) + os.pathsep + env.get("PYTHONPATH", "")
    env.update(OPENBLAS_NUM_THREADS="1", MPLBACKEND="Agg", PYTHONUNBUFFERED="1")
    return env
