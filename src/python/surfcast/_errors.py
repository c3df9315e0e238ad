"""The exceptions of the surfcast package (raised by its C++ module as well)."""

import re


class FormulaError(ValueError):
    """A formula that does not parse or compile.

    Attributes: ``message`` (what is wrong), ``column`` (1-based, in ``formula``), ``formula``.
    ``str()`` gives the message, the formula and a caret line under the column.
    """

    def __init__(self, message, column, formula, described=None):
        super().__init__(message)
        self.message = message
        self.column = column
        self.formula = formula
        self._described = described

    def __str__(self):
        return self._described or "formula:1:%d: %s" % (self.column, self.message)


class SceneError(ValueError):
    """A scene file that cannot be read as a scene: ``file``, ``line`` and ``message``."""

    def __init__(self, text):
        super().__init__(text)
        match = re.match(r"^(.*?):(\d+): (.*)$", text, re.S)
        self.file, self.line, self.message = (match.group(1), int(match.group(2)), match.group(3)) if match else (
            None, None, text)


class NoContextError(RuntimeError):
    """No GL context could be made for the GPU renderer.

    ``backends`` lists what was tried and why each failed (the message's lines).
    """

    def __init__(self, text):
        super().__init__(text)
        self.backends = [line.strip() for line in re.split(r"[;\n]", text) if line.strip()]
