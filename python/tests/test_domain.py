"""Domain.parse / Domain.load / paper_domain and DomainError's diagnostics."""

import pytest

import ferret

# Line 3 uses a feature nobody declares: `colour` starts after
# "feature k(?x : object) := <", 27 characters, so at column 28.
BAD = """look-at(?o : object){ robot-actions: (look-at(?o)) }
feature m(?x : object) by look-at(?x);
feature k(?x : object) := <colour(?x)>;
"""


def test_diagnostics_name_line_and_column():
    with pytest.raises(ferret.DomainError) as e:
        ferret.Domain.parse(BAD)
    errors = [d for d in e.value.diagnostics if d.severity == "error"]
    assert [(d.line, d.column, d.code) for d in errors] == [(3, 28, "unknown-feature")]
    assert "colour" in errors[0].message
    # str(err) is the rendered report: file:line:col first, then the line.
    text = str(e.value)
    assert text.startswith("<string>:3:28: error[unknown-feature]:")
    assert "feature k(?x : object) := <colour(?x)>;" in text


def test_syntax_error_position():
    # The second line stops after "feature m(" (10 characters): column 11.
    with pytest.raises(ferret.DomainError) as e:
        ferret.Domain.parse("look-at(?o : object){ robot-actions: (look-at(?o)) }\nfeature m(;\n")
    first = e.value.diagnostics[0]
    assert (first.line, first.column, first.code) == (2, 11, "syntax")


def test_load_names_the_file(tmp_path):
    path = tmp_path / "bad.fer"
    path.write_text(BAD)
    with pytest.raises(ferret.DomainError) as e:
        ferret.Domain.load(path)
    assert str(e.value).startswith(f"{path}:3:28:")
    good = tmp_path / "good.fer"
    good.write_text(BAD.replace("colour", "m"))
    assert ferret.Domain.load(str(good)).queries() == []


def test_load_missing_file_is_a_domain_error(tmp_path):
    with pytest.raises(ferret.DomainError) as e:
        ferret.Domain.load(tmp_path / "missing.fer")
    assert "missing.fer" in str(e.value)
    assert e.value.diagnostics == []


def test_paper_domain_queries():
    d = ferret.paper_domain()
    assert d.name == "paper"
    assert d.queries() == ["marked", "marked-gas-bottle", "ethanol-container", "tea-cup"]


def test_domain_error_is_a_ferret_error():
    assert issubclass(ferret.DomainError, ferret.FerretError)
    assert issubclass(ferret.FerretError, Exception)
