"""Sweeps of many seeded runs: a resumable SQLite store and serial/process/Dask executors.

An outer room: it imports the core (engine, baselines), never the other way round.
"""
