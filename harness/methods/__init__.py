"""What the studies share: the Dask client, the sweep store, continuation, the paper's cases,
fault signals, the result cache and the process pool.  A method never uses a study."""
