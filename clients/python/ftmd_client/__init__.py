"""Python client of ftmd, the friction tuned mass damper design service.

    from ftmd_client import Client, FtmdError
    ftmd = Client("http://127.0.0.1:8080")   # Client(library=True): in process
                                             # Client(): the local CLI
    d = ftmd.design(r=0.1, fe=1, criterion="minmax")
    d.omega_a, d.mu, d.peak.y1               # a results.Design; d.raw the JSON

Standard library only (Python >= 3.11); numpy arrays in answers when numpy
is importable, tqdm for progress=True when installed.  Typed results and
how a JSON null reads: ftmd_client.results; asyncio: AsyncClient.  The
fields are those of docs/api.md.  Studies (grids of requests, resumable,
on Dask): ftmd_client.study.
"""
from .aio import AsyncClient
from .client import ENDPOINTS, Client, FtmdError

# The service's version (FTMD_VERSION_STRING in core/include/ftmd.h, which
# tests/python/run.sh checks this against).
__version__ = "0.1.0"

__all__ = ["Client", "AsyncClient", "FtmdError", "ENDPOINTS", "__version__"]
