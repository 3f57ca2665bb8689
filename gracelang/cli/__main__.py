"""`python -m gracelang.cli ...` runs `gracec ...`."""

from gracelang.cli import main

raise SystemExit(main())
