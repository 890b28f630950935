"""The edge of trisearch: every input is read and every output written through here.

Readers (:mod:`~trisearch.io.read`, :mod:`~trisearch.io.formats`) take regular files only, up
to a documented size (:mod:`~trisearch.io.limits`), parse with bounded nesting and numbers and
refuse YAML aliases; :mod:`~trisearch.io.values` checks numbers strictly (no booleans, finite,
sane magnitude); :mod:`~trisearch.io.records` checks traces and counterexample records;
:mod:`~trisearch.io.sqlite` checks stores.  Writers (:mod:`~trisearch.io.write`,
:mod:`~trisearch.io.outdir`) write atomically, refuse links, FIFOs and devices as targets and
never replace or delete a file the program did not write.  Every refusal is one
:class:`~trisearch.errors.InputError` line naming the file, the member and a bounded value.

>>> from trisearch.io import bounded
>>> bounded([1] * 1000).endswith("...") or "items" in bounded([1] * 1000)
True
"""

from trisearch.io.formats import json_depth, loads_json, loads_toml, loads_yaml
from trisearch.io.limits import (
    MAX_COORDINATE,
    MAX_DEPTH,
    MAX_IMAGE_BYTES,
    MAX_TEXT_BYTES,
    bounded,
    shown_path,
)
from trisearch.io.outdir import LEDGER, build_dir, foreign_entries, install_tree, prepare_out_dir
from trisearch.io.read import check_input_file, describe_os_error, read_bytes, read_text
from trisearch.io.records import (
    check_counterexample_run,
    check_drawn_trace,
    check_trace_header,
    check_trace_lines,
    read_json_lines,
)
from trisearch.io.scale import check_scale
from trisearch.io.sqlite import check_database_file, check_schema
from trisearch.io.values import check_coordinates, check_geometry, number
from trisearch.io.write import (
    atomic_path,
    atomic_write,
    check_output_file,
    default_mode,
    make_parents,
)

__all__ = [
    "LEDGER",
    "MAX_COORDINATE",
    "MAX_DEPTH",
    "MAX_IMAGE_BYTES",
    "MAX_TEXT_BYTES",
    "atomic_path",
    "make_parents",
    "atomic_write",
    "bounded",
    "build_dir",
    "check_coordinates",
    "check_geometry",
    "check_counterexample_run",
    "check_drawn_trace",
    "check_database_file",
    "check_input_file",
    "check_output_file",
    "check_scale",
    "check_schema",
    "check_trace_header",
    "check_trace_lines",
    "default_mode",
    "describe_os_error",
    "foreign_entries",
    "install_tree",
    "json_depth",
    "loads_json",
    "loads_toml",
    "loads_yaml",
    "number",
    "prepare_out_dir",
    "read_bytes",
    "read_json_lines",
    "read_text",
    "shown_path",
]
