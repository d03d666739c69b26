"""Axes helper shared by the plotting modules of every package.

matplotlib is imported lazily, inside :func:`axes`, and only when no axes are given; importing
this module costs nothing. Computation modules never import it: only the ``plot`` modules do.
"""

from __future__ import annotations


def axes(ax=None, nrows=1):
    """Return ``ax``, or new axes in a new figure when ``ax`` is None.

    Parameters
    ----------
    ax : matplotlib Axes or sequence of Axes, optional
        Axes to draw on; returned unchanged when given.
    nrows : int
        Number of stacked axes (sharing the x axis) to create when ``ax`` is None.

    Returns
    -------
    matplotlib Axes, or an array of ``nrows`` Axes when ``nrows > 1``
    """
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    _, grid = plt.subplots(nrows, 1, sharex=True, squeeze=False)
    column = grid[:, 0]
    return column if nrows > 1 else column[0]
