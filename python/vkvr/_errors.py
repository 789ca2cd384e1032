"""The exceptions vkvr raises for bad input (the native module raises them too)."""


class InputError(ValueError):
    """Something wrong with what was given: a spec, a mesh, an image, an option.

    ``str(error)`` is the whole message; ``file`` names the file (empty for an
    argument), ``where`` the place inside it (a JSON pointer such as
    ``/view/up``, ``line 3, column 7``, ``pixel (5, 2) channel G``, an
    argument's name) and ``detail`` what was wrong or expected.
    """

    def __init__(self, message: str, file: str = "", where: str = "", detail: str = ""):
        super().__init__(message)
        self.file = file
        self.where = where
        self.detail = detail


class SpecError(InputError):
    """A generation spec that does not validate.

    ``pointer`` is the JSON pointer (RFC 6901) of the offending value, e.g.
    ``/transfer_function/points/2/extinction``, or None when the document is
    not JSON at all (``where`` then says the line and column).
    """

    @property
    def pointer(self):
        return self.where if self.where.startswith("/") else None
