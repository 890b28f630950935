"""Verification helpers used by the property suites: continuous-time distances, counterexample
reports.  An outer room: it imports the core, never the other way round."""
