"""nbgrader's exchange on a shared server, with the two holes of its defaults closed.

nbgrader's own exchange (``nbgrader.exchange.default``) is a folder everyone can write to:
``release_assignment`` makes ``<root>/<course>/inbound`` ``2733`` (others may create entries
but not list them; set-group-id, so what a student creates there takes the *instructor's*
group), and ``submit`` then makes the student's submission world-readable (files ``0644``,
folders ``0755``) and its top folder ``0777``. A classmate who learns the submission's name
(``<user>+<assignment>+<timestamp>+<random>``, printed in ``submit``'s log)
can read it, rewrite it or delete it. And ``collect`` files each submission under the name
it *claims* (``nbgrader submit --student=bob`` run by alice makes a submission "of bob"):
with ``check_owner`` it only logs a warning, then collects it as bob's.

The course configures two replacements, by nbgrader's own factory
(``c.ExchangeFactory.submit``, ``c.ExchangeFactory.collect``; see ``README.md`` beside this
file, "On a shared server"):

- :class:`PrivateSubmit`: the submission is readable by its owner and the instructors'
  group only (files ``0640``, folders ``0750``, the top folder ``0770`` so that the
  instructors can remove it), nothing for others. The group is the one the inbound folder
  hands down (the releasing instructor's, or the exchange's with ``groupshared``); a student
  who is in that group themselves (e.g. everyone's primary group is ``users``) is refused,
  since the group would then not keep classmates out.
- :class:`OwnerCheckedCollect`: with ``check_owner`` (nbgrader's default), a submission
  whose Unix owner is not the student it names is not collected (an error names it); the
  latest submission that is the student's own is collected instead.

:class:`PrivateSubmit` also closes the student's cache to others (``0700``): nbgrader makes it
with the umask, and it holds a copy of each submission and its secret.

Feedback needs nothing more: ``release_feedback`` writes each file as
``<root>/<course>/feedback/<hash>.html`` in a folder others can traverse but not list, the
hash made from the secret that ``submit`` put in the student's submission and in their own
cache (``$JUPYTER_DATA_DIR/nbgrader_cache``, closed by :class:`PrivateSubmit`);
``fetch_feedback`` finds only the files whose hashes the student's own secrets give.
"""

from __future__ import annotations

import glob
import os
import pwd
import shutil
import stat
import tempfile

from nbgrader.exchange.default.collect import ExchangeCollect
from nbgrader.exchange.default.submit import ExchangeSubmit

FILE_MODE = 0o640
DIR_MODE = 0o750
TOP_MODE = 0o770


class PrivateSubmit(ExchangeSubmit):
    """nbgrader's ``submit``, then the submission closed to everyone but its owner and the
    instructors' group (see the module docstring)."""

    def init_dest(self):
        super().init_dest()
        info = os.stat(self.inbound_path)
        # what the submission's entries will belong to: the inbound's group if it hands it
        # down (set-group-id), else the student's own
        gid = info.st_gid if info.st_mode & stat.S_ISGID else os.getegid()
        if os.getuid() != info.st_uid and gid in {os.getegid(), *os.getgroups()}:
            self.fail(
                f"The exchange's inbound folder {self.inbound_path} gives submissions a group "
                "you are in yourself, so other students could read your submission: the "
                "instructor must give it a group of the instructors only "
                "(chgrp <instructors> inbound; chmod 2733 inbound)."
            )

    def do_copy(self, src, dest, log=None):
        """nbgrader's copy (its ignore, include and size rules), but into the inbound folder
        without ``copystat``: ``copytree`` gives the new folder the mode of the student's,
        which drops the set-group-id bit, so the files ``submit`` writes next
        (``timestamp.txt``, ``submission_secret.txt``) would take the student's group and
        the instructors could not read them. Staged in a private folder, then copied in by
        content, every entry keeps the group the inbound folder hands down."""
        if os.path.dirname(os.path.abspath(dest)) != os.path.abspath(self.inbound_path):
            return super().do_copy(src, dest, log)
        with tempfile.TemporaryDirectory(prefix="rotkit-submit-") as tmp:
            staged = os.path.join(tmp, "submission")
            super().do_copy(src, staged, log)
            os.mkdir(dest)
            for folder, dirs, files in os.walk(staged):
                target = os.path.normpath(os.path.join(dest, os.path.relpath(folder, staged)))
                for name in dirs:
                    os.mkdir(os.path.join(target, name))
                for name in files:
                    shutil.copyfile(os.path.join(folder, name), os.path.join(target, name))

    def copy_files(self):
        super().copy_files()
        dest = os.path.join(self.inbound_path, self.assignment_filename)
        self.set_perms(dest, fileperms=FILE_MODE, dirperms=DIR_MODE)
        os.chmod(dest, TOP_MODE)
        # the student's cache holds a copy of the submission and its secret (which names the
        # feedback): nbgrader creates it with the umask, world-readable under a home of 0755
        os.chmod(self.cache, 0o700)


def owner_name(path: str) -> str:
    uid = os.stat(path).st_uid
    try:
        return pwd.getpwuid(uid).pw_name
    except KeyError:
        return f"uid {uid}"


class OwnerCheckedCollect(ExchangeCollect):
    """nbgrader's ``collect``, which with ``check_owner`` refuses a submission whose Unix
    owner is not the student it names, instead of collecting it with a warning."""

    def init_src(self):
        super().init_src()
        if not self.check_owner:
            return
        student = self.coursedir.student_id or "*"
        pattern = os.path.join(self.inbound_path, f"{student}+{self.coursedir.assignment_id}+*")
        own: dict[str, list[dict]] = {}
        for path in glob.glob(pattern):
            record = self._path_to_record(path)
            owner = owner_name(path)
            if owner != record["username"]:
                self.log.error(
                    "Not collected: %s claims to be %s's submission but belongs to %s.",
                    path,
                    record["username"],
                    owner,
                )
                continue
            own.setdefault(record["username"], []).append(record)
        self.src_records = [self._pick(records) for records in own.values()]

    def _pick(self, records: list[dict]) -> dict:
        """The latest submission, or with ``before_duedate`` the latest one on time if any:
        the rule of nbgrader's ``collect``."""
        records = self._sort_by_timestamp(records)
        if self.before_duedate and self.duedate is not None:
            on_time = [r for r in records if r["timestamp"] <= self.duedate]
            if on_time:
                return on_time[0]
        return records[0]
