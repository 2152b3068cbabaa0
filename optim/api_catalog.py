"""The public API of the catalogs: load, locate, show and validate the drone and solar-cell catalogs.

``optim catalog path|show|validate`` and the ``--drones/--cells/--add-drones/--add-cells`` options
of every command call these. Same conventions as :mod:`optim.api` (results are DataFrames with the
columns of the command line's JSON, :class:`optim.errors.InputError` naming the keyword at fault);
only the standard library is imported at start-up.

References
----------
.. [1] W. Woźniak, M. Jessa, Sensors 21 (2021) 2772, :doi:`10.3390/s21082772`.
"""

from __future__ import annotations

from pathlib import Path

from optim.api_keywords import check_choice, check_path
from optim.errors import InputError

#: The two catalogs [-].
KINDS = ("drones", "cells")


def _load(kind, path, add, cached=True):
    from optim import catalog

    if path is not None:
        check_path("path", path, "a catalog CSV path or None (bundled)")
    loaded = ((catalog.drones if kind == "drones" else catalog.cells) if cached else
              (catalog.load_drones if kind == "drones" else catalog.load_cells))(path)
    if add is None:
        return loaded
    check_path("add", add, "a catalog CSV path (rows to add) or None")
    return catalog.add_rows(loaded, add, kind)


def load_drones(path=None, *, add=None):
    """The drone catalog in SI units (bundled Table 1 of [1] by default), with your rows added.

    Parameters
    ----------
    path : str or Path, optional
        A drone catalog CSV (see ``catalogs/drones.csv`` for the format) [-].
    add : str or Path, optional
        A drone CSV whose rows are added (``--add-drones``): a drone with a model name of the
        catalog replaces that row, another clashing id is refused, the ``# catalog`` and
        ``# version`` lines may be left out [-].

    Returns
    -------
    pandas.DataFrame
        One row per drone (SI columns: ``speed`` [m/s], ``flight_time`` [s], ``mass`` [kg], ...) [-].
    """
    return _load("drones", path, add)


def load_cells(path=None, *, add=None):
    """The solar-cell catalog in SI units (bundled Table 2 of [1] by default), with your rows added.

    Parameters
    ----------
    path : str or Path, optional
        A cell catalog CSV [-].
    add : str or Path, optional
        A cell CSV whose rows are added (``--add-cells``); a clashing id is refused [-].

    Returns
    -------
    pandas.DataFrame
        One row per cell (``power_per_area`` [W/m^2], ...) [-].
    """
    return _load("cells", path, add)


def load_catalogs(drones=None, cells=None):
    """Both catalogs: ``(drones, cells)``; each a path, an already loaded frame, or None (bundled).

    Parameters
    ----------
    drones, cells : str, Path, pandas.DataFrame or None
        Catalog file, frame from :func:`load_drones` / :func:`load_cells`, or the bundled one [-].

    Returns
    -------
    tuple of pandas.DataFrame
        ``(drones, cells)`` [-].
    """
    def one(value, loader, name):
        if hasattr(value, "columns"):
            return value.copy()
        if value is not None:  # drones=5: a raw TypeError of open()
            check_path(name, value, f"a catalog CSV path, a frame of load_{name}, or None (bundled)")
        return loader(value)

    cells = one(cells, load_cells, "cells")
    if len(cells) == 0:  # a file without rows is refused at load; a frame filtered to nothing here
        raise InputError("the cell catalog frame has no rows; expected at least one cell", parameter="cells")
    return one(drones, load_drones, "drones"), cells


def catalog_paths(kind=None):
    """Where the bundled catalog files are (``optim catalog path``): copy one to start your own.

    Parameters
    ----------
    kind : {"drones", "cells"}, optional
        One of them (default both, drones first) [-].

    Returns
    -------
    pandas.DataFrame
        Columns ``kind`` and ``path`` (the file, as text), one row per catalog [-].
    """
    import pandas as pd

    from optim import catalog

    if kind is not None:
        check_choice("kind", kind, KINDS)
    return pd.DataFrame([{"kind": k, "path": str(catalog.catalog_dir() / f"{k}.csv")}
                         for k in ((kind,) if kind else KINDS)])


def _meta_lines(path):
    """Number of the metadata and blank lines before a catalog's header [-]."""
    n = 0
    for line in Path(path).read_text(encoding="utf-8-sig").splitlines():
        if line.strip() and not line.strip().startswith("#"):
            break
        n += 1
    return n


def catalog_table(kind, path=None):
    """A catalog as its file has it (``optim catalog show``): catalog units and the source columns.

    The file is checked first as every command reads it (:func:`load_drones` / :func:`load_cells`).

    Parameters
    ----------
    kind : {"drones", "cells"}
        Which catalog [-].
    path : str or Path, optional
        A catalog file instead of the bundled one [-].

    Returns
    -------
    pandas.DataFrame
        The file's columns in its order (``battery_capacity_mAh``, ``speed_kmh``, ..., ``source``);
        only an empty cell is missing (a model named ``NA`` stays text) [-].
    """
    import pandas as pd

    check_choice("kind", kind, KINDS)
    if path is None:
        path = catalog_paths(kind)["path"].iloc[0]
    _load(kind, path, None, cached=False)  # check it first
    return pd.read_csv(path, comment=None, skiprows=_meta_lines(path), encoding="utf-8-sig",
                       keep_default_na=False, na_values=[""])


def catalog_kind(path):
    """``"drones"`` or ``"cells"``: what a catalog file holds, by its ``# catalog:`` line or its id column.

    Parameters
    ----------
    path : str or Path
        A catalog file [-].

    Returns
    -------
    str
        ``"drones"`` or ``"cells"`` [-].
    """
    check_path("path", path, "a catalog CSV path")
    try:
        lines = Path(path).read_text(encoding="utf-8-sig").splitlines()
    except OSError as exc:
        raise InputError(f"{path}: cannot read ({exc.strerror})") from None
    except UnicodeDecodeError as exc:  # worded as the loader words it
        raise InputError(f"{path}: not UTF-8 text (byte {exc.start}); save the catalog as UTF-8 CSV") from None
    for line in lines:
        text = line.strip()
        if text.startswith("#"):
            key, _, value = text.lstrip("#").partition(":")
            if key.strip() == "catalog" and value.strip() in KINDS:
                return value.strip()
            continue
        if text:
            first = text.split(",")[0].strip()
            if first in ("drone_id", "cell_id"):
                return "drones" if first == "drone_id" else "cells"
            break
    else:  # no header: nothing to tell the kind by, and nothing --kind would make valid
        what = "empty file" if not any(line.strip() for line in lines) else "no header row"
        raise InputError(f"{path}: {what}; expected a drones or cells catalog CSV (a header starting with drone_id "
                         "or cell_id)")
    raise InputError(f"{path}: cannot tell drones from cells (no '# catalog:' line, header not starting with "
                     "drone_id or cell_id); give {kind} drones|cells", parameter="kind", refs=("kind",))


def validate_catalog(path, kind=None, *, added=False):
    """Check a catalog file as the other commands read it (``optim catalog validate``).

    Parameters
    ----------
    path : str or Path
        The catalog file [-].
    kind : {"drones", "cells"}, optional
        Which catalog (default: the ``# catalog:`` line, else the id column of the header) [-].
    added : bool
        Check it as ``add=`` (``--add-drones/--add-cells``) would: metadata lines optional, ids
        must not clash with the bundled catalog [-].

    Returns
    -------
    pandas.DataFrame
        One row: ``file``, ``kind``, ``valid`` (True: a file that is not valid raises
        :class:`optim.errors.InputError` naming its line and column), then ``rows`` and
        ``version`` (the file's ``# version:``), or with ``added`` ``new_rows`` and
        ``merged_rows`` (rows of the bundled catalog with it added) [-].
    """
    import pandas as pd

    check_path("path", path, "a catalog CSV path")
    if kind is not None:
        check_choice("kind", kind, KINDS)
    if not isinstance(added, bool):
        raise InputError(f"got {type(added).__name__}; allowed: True or False", parameter="added")
    kind = kind or catalog_kind(path)
    row = {"file": str(path), "kind": kind, "valid": True}
    if added:
        base = _load(kind, None, None)
        merged = _load(kind, None, path)
        row.update(new_rows=len(merged) - len(base), merged_rows=len(merged))
    else:
        frame = _load(kind, path, None, cached=False)
        row.update(rows=len(frame), version=frame.attrs.get("catalog", {}).get("version"))
    return pd.DataFrame([row])
