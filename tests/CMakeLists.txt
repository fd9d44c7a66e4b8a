# Integration tests that span several libraries and modules.
