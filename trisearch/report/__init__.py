"""Coverage and correctness reports: one offline HTML page and its Markdown twin.

An outer room (ARCHITECTURE.md): it imports the core and the plotting, never the other way
round.  :func:`build_report` writes the report; :mod:`.coverage` computes exact coverage.
"""
