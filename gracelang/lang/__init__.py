"""lang stage of gracelang: parser, AST, semantic checks, diagnostics, formatter
(docs/language.md, docs/architecture.md)."""
