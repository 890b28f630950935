"""The logic behind :mod:`trisearch.strategies` (import from there), and the value object
they draw, :class:`~trisearch.verify.cases.Case` (import it from :mod:`trisearch.verify.cases`)."""
