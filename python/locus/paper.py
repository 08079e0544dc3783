"""The reproduction of Hess (1983), as ``locus paper`` computes it."""

import os

from . import _locus


def reproduce(out_dir=None, fig7_gain=1.0):
    """Run the paper study and return its summary.

    Parameters
    ----------
    out_dir : str or os.PathLike, optional
        When given, the summary is also written to ``out_dir/summary.json`` (the directory is
        created; the file is replaced atomically). The figures, report.md and the time
        histories are the ``locus paper`` command's.
    fig7_gain : float
        K_v of the Fig. 7 effective vehicle K_v/s (rows 5, 6); the paper gives none (1).

    Returns
    -------
    dict
        The numbers of ``summary.json`` of ``locus paper --fig7-gain K_v`` (its keys but
        "files" and "time_histories"): "fig11", "fig12", "instability", "ap1",
        "rate_control", "fig10", "table2", "fig13", "claims" (each with its verdict). Complex
        numbers are {"re", "im"}; infinities and nan are None.
    """
    path = ""
    if out_dir is not None:
        os.makedirs(out_dir, exist_ok=True)
        path = os.path.join(os.fspath(out_dir), "summary.json")
    return _locus.paper_summary(float(fig7_gain), path)
