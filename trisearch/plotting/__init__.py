"""Pictures (matplotlib, Agg).  An outer room: the core never imports it."""
