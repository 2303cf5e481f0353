"""Helpers of the browser test (tests/test_browser.py): a private JupyterLab server
(:mod:`tests.browser.lab`) and Playwright helpers that act on it as a student would
(:mod:`tests.browser.page`)."""
