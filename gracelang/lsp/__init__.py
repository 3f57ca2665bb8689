"""lsp: the language server of `.grace` files (`gracec lsp`), on pygls.

Built on the compiler's own front end and checks (never a second implementation); it imports
`lang`, `compiler.frontend` and `schema`, and the criteria registry only through
`default_backends()`, so no torch, pinocchio or pybullet is loaded.
"""

from gracelang.lsp.server import GraceServer, build_server

__all__ = ["GraceServer", "build_server"]
