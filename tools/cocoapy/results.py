"""The folders of a pipeline run (results/<case>/<stage>/) and JSON results."""
import json
import os

from .errors import CocoaReadError
from .prm import read_prm

STAGES = ("wave", "floor", "dem", "ejecta", "dispersion", "photometry")


def read_json(path):
    """A JSON file cocoa wrote, as a dict."""
    try:
        with open(path) as f:
            return json.load(f)
    except OSError as e:
        raise CocoaReadError(f"{path}: cannot open ({e.strerror})")
    except json.JSONDecodeError as e:
        raise CocoaReadError(f"{path}, line {e.lineno}: not JSON ({e.msg})")


class Run:
    """The results of one pipeline run under @p root: path(stage, file) and
    each stage's parameters (its <stage>.parameters.prm; {} for a stage not run)."""

    def __init__(self, root):
        if not os.path.isdir(root):
            raise CocoaReadError(f"{root}: no such results folder")
        self.root = root
        self.prm = {}
        for stage in STAGES:
            p = os.path.join(root, stage, stage + ".parameters.prm")
            self.prm[stage] = read_prm(p) if os.path.exists(p) else {}

    def path(self, *parts):
        """root/parts..., e.g. path("photometry", "lightcurve.csv")."""
        return os.path.join(self.root, *parts)

    def p(self, stage, key, default="?"):
        """The value of entry @p key ("Section/Name") in @p stage's parameters."""
        return self.prm[stage].get(key, default)
