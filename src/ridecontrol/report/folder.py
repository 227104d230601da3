"""Tolerant reading of a study's output folder.

Every read goes through :class:`StudyFolder`, which records a
:class:`~ridecontrol.report.model.Problem` for a file that is missing or cannot be
read and returns None instead of raising, so the report renders the rest. Files
read successfully are remembered with their SHA-256 for the provenance block.
"""

from __future__ import annotations

import csv
import hashlib
import io
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TypeVar

import xarray as xr

from .model import Problem

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"

_Content = TypeVar("_Content")


def sha256_of(path: Path) -> str:
    """SHA-256 hex digest of a file.

    Parameters
    ----------
    path : pathlib.Path
        The file, read in blocks of 1 MiB.

    Returns
    -------
    str
        64 hex digits.
    """
    digest = hashlib.sha256()
    with path.open("rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


@dataclass
class StudyFolder:
    """A study's output folder, read file by file with the problems written down.

    Parameters
    ----------
    root : pathlib.Path
        The folder; names passed to the readers are relative to it.
    problems : list of Problem
        Filled by the readers.
    hashes : dict
        Name → SHA-256 of every file read successfully.
    """

    root: Path
    problems: list[Problem] = field(default_factory=list)
    hashes: dict[str, str] = field(default_factory=dict)

    def name_of(self, path: Path) -> str:
        """Path shown to the reader: relative to the folder when inside it.

        Parameters
        ----------
        path : pathlib.Path
            A file the report read.

        Returns
        -------
        str
            The path as the report shows it.
        """
        try:
            return str(path.resolve().relative_to(self.root.resolve()))
        except ValueError:
            return str(path)

    def has(self, name: str) -> bool:
        """Whether the folder holds a file or folder of this name.

        Parameters
        ----------
        name : str
            Name relative to the folder.

        Returns
        -------
        bool
            True when it exists.
        """
        return (self.root / name).exists()

    def _locate(self, name: str | Path, required: bool) -> Path | None:
        path = self.root / name
        if path.is_file():
            return path
        if required:
            self.problems.append(Problem(self.name_of(path), "missing" if not path.exists() else "not a file"))
        return None

    def _fail(self, path: Path, reason: str) -> None:
        self.problems.append(Problem(self.name_of(path), reason))

    def _remember(self, path: Path) -> None:
        self.hashes[self.name_of(path)] = sha256_of(path)

    def _read(self, name: str | Path, required: bool, load: Callable[[Path], _Content]) -> _Content | None:
        """The file loaded by ``load``, or None with the problem recorded (missing and required, or unreadable)."""
        path = self._locate(name, required)
        if path is None:
            return None
        try:
            content = load(path)
        except Unreadable as why:
            self._fail(path, str(why))
            return None
        self._remember(path)
        return content

    def netcdf(self, name: str | Path, required: bool = True) -> xr.Dataset | None:
        """A NetCDF file loaded into memory, or None (problem recorded when required or corrupt).

        Parameters
        ----------
        name : str or path
            File name relative to the folder (an absolute path is used as is).
        required : bool
            Record a problem when the file is missing.

        Returns
        -------
        xarray.Dataset or None
            The data.
        """
        return self._read(name, required, load_netcdf)

    def csv_table(self, name: str, required: bool = True) -> tuple[list[str], list[list[str]]] | None:
        """A CSV file as header and rows of strings, or None when missing or malformed.

        Parameters
        ----------
        name : str
            CSV file name relative to the folder.
        required : bool
            Whether a missing table is a problem of the report.

        Returns
        -------
        (headers, rows) or None
            Cells exactly as written in the file (see :func:`load_csv` for what is malformed).
        """
        return self._read(name, required, load_csv)

    def png(self, name: str, required: bool = True) -> bytes | None:
        """A PNG image's bytes after checking that it decodes, or None.

        Parameters
        ----------
        name : str
            Image file name relative to the folder.
        required : bool
            Whether a missing image is a problem (an optional figure is skipped silently).

        Returns
        -------
        bytes or None
            The file's content, as embedded in the report.
        """
        return self._read(name, required, load_png)


class Unreadable(Exception):
    """A present file that cannot be used; the message says why (it becomes the report's problem)."""


def load_netcdf(path: Path) -> xr.Dataset:
    """A NetCDF file loaded into memory as an :class:`xarray.Dataset` (complex variables decoded).

    Parameters
    ----------
    path : pathlib.Path
        The file, opened with the netCDF4 engine and closed again once its data are in memory.

    Raises
    ------
    Unreadable
        If opening or loading it fails, whatever the error (its type and message are kept).
    """
    try:
        with xr.open_dataset(path, engine="netcdf4", auto_complex=True) as ds:
            return ds.load()
    except Exception as exc:  # any reader failure means "unreadable"; say which and go on
        raise Unreadable(f"not a readable NetCDF file ({type(exc).__name__}: {exc})") from exc


def load_csv(path: Path) -> tuple[list[str], list[list[str]]]:
    """A CSV file's header and rows, every row as long as the header.

    Parameters
    ----------
    path : pathlib.Path
        The file (UTF-8).

    Returns
    -------
    (headers, rows)
        Cells as strings.

    Raises
    ------
    Unreadable
        If it is not CSV text, has no data row or a row of another length.
    """
    try:
        records = list(csv.reader(io.StringIO(path.read_text(encoding="utf-8"))))
    except (UnicodeDecodeError, csv.Error) as exc:
        raise Unreadable(f"not a readable CSV file ({exc})") from exc
    if len(records) < 2:
        raise Unreadable("no data rows (header only or empty)")
    headers, rows = records[0], records[1:]
    for number, row in enumerate(rows, start=2):
        if len(row) != len(headers):
            raise Unreadable(f"line {number} has {len(row)} cells, the header has {len(headers)}")
    return headers, rows


def load_png(path: Path) -> bytes:
    """A PNG file's bytes, unchanged, after checking its signature and that it decodes.

    Parameters
    ----------
    path : pathlib.Path
        The file, decoded once with Pillow to find damaged data.

    Raises
    ------
    Unreadable
        If it is not a PNG image or its data are damaged.
    """
    data = path.read_bytes()
    if not data.startswith(PNG_SIGNATURE):
        raise Unreadable("not a PNG image (wrong file signature)")
    try:
        from PIL import Image  # Pillow (matplotlib's dependency) is loaded only when a PNG is checked

        with Image.open(io.BytesIO(data)) as image:
            image.load()
    except Exception as exc:  # truncated or damaged image data
        raise Unreadable(f"damaged PNG image ({type(exc).__name__}: {exc})") from exc
    return data


__all__ = ["PNG_SIGNATURE", "StudyFolder", "Unreadable", "load_csv", "load_netcdf", "load_png", "sha256_of"]
