"""The independent oracles the tests hold the models against: the paper's equations for scipy's
integrators, and the monolithic coupled run of drive, unbalance and rotor."""
