"""The Dask client the studies run on: an existing scheduler, or a local cluster of processes."""
from __future__ import annotations

import os

from harness.errors import UserError


class Cluster:
    """A client on ``scheduler``, or on a LocalCluster of ``workers`` processes."""

    def __init__(self, workers: int | None, scheduler: str | None):
        import logging

        from dask.distributed import Client, LocalCluster
        if not logging.getLogger().isEnabledFor(logging.INFO):
            logging.getLogger("distributed").setLevel(logging.ERROR)   # the cluster's chatter
        self.cluster = None
        if scheduler:
            try:
                self.client = Client(scheduler, timeout="10s")
            except (OSError, TimeoutError) as error:
                raise UserError(f"cannot reach the Dask scheduler at {scheduler!r}: {error}") from None
        else:
            import dask
            n = workers or os.cpu_count() or 1
            # no dashboard, so no use for the workers' profiler, which samples the running point's
            # stack every 10 ms (under the GIL)
            with dask.config.set({"distributed.worker.profile.enabled": False}):
                self.cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                                            dashboard_address=None, scheduler_kwargs={"dashboard": False},
                                            silence_logs=logging.ERROR)
            self.client = Client(self.cluster)

    def __enter__(self):
        return self.client

    def __exit__(self, *exc):
        self.client.close()
        if self.cluster is not None:
            self.cluster.close()
