"""Reading columnar data: accepted layouts and every rejected file, with its position."""

from __future__ import annotations

import numpy as np
import pytest

from unsteady_frames.core.columnar import read_columnar
from unsteady_frames.core.errors import DataError
from unsteady_frames.core.samples import Samples, validate_samples

GOOD_ROWS = "0 1 2 3\n0.5 1.5 2.5 3.5\n1 2 3 4\n"
EXPECTED_T = np.array([0.0, 0.5, 1.0])
EXPECTED_POSITION = np.array([[1.0, 2.0, 3.0], [1.5, 2.5, 3.5], [2.0, 3.0, 4.0]])


def read_error(data: bytes | str, **limits: int) -> DataError:
    with pytest.raises(DataError) as info:
        read_columnar(data, **limits)
    return info.value


def assert_good(samples: Samples) -> None:
    # The cells are short decimals, so parsing must give the nearest doubles: exact equality.
    np.testing.assert_array_equal(samples.t, EXPECTED_T)
    np.testing.assert_array_equal(samples.position, EXPECTED_POSITION)


# ----------------------------------------------------------------------------
# accepted layouts


@pytest.mark.parametrize(
    "text",
    [
        GOOD_ROWS,
        GOOD_ROWS.replace(" ", "\t"),
        GOOD_ROWS.replace(" ", " \t  "),
        GOOD_ROWS.replace(" ", ","),
        GOOD_ROWS.replace(" ", " , "),
        GOOD_ROWS.replace(" ", ";"),
        GOOD_ROWS.replace(" ", "; "),
    ],
    ids=[
        "spaces",
        "tabs",
        "mixed-blanks",
        "comma",
        "comma-spaced",
        "semicolon",
        "semicolon-spaced",
    ],
)
def test_each_separator_is_accepted(text: str) -> None:
    assert_good(read_columnar(text))


def test_header_row_is_recognised_and_kept() -> None:
    samples = read_columnar("time, T, N, B\n" + GOOD_ROWS.replace(" ", ","))
    assert samples.header == ("time", "T", "N", "B")
    assert_good(samples)


def test_header_may_follow_comments_and_blank_lines() -> None:
    samples = read_columnar("# made by hand\n\n   \nt x1 x2 x3\n" + GOOD_ROWS)
    assert samples.header == ("t", "x1", "x2", "x3")
    assert_good(samples)


def test_no_header_gives_none() -> None:
    assert read_columnar(GOOD_ROWS).header is None


def test_whole_line_and_trailing_comments_are_ignored() -> None:
    text = "# t x y z\n0 1 2 3 # first\n# middle\n0.5 1.5 2.5 3.5#tight\n1 2 3 4   # last\n"
    assert_good(read_columnar(text))


def test_crlf_and_cr_line_endings_are_accepted() -> None:
    assert_good(read_columnar(GOOD_ROWS.replace("\n", "\r\n")))
    assert_good(read_columnar(GOOD_ROWS.replace("\n", "\r")))


def test_utf8_bom_and_utf8_comments_are_accepted() -> None:
    data = b"\xef\xbb\xbf# caf\xc3\xa9 \xe2\x80\x94 donn\xc3\xa9es\n" + GOOD_ROWS.encode()
    assert_good(read_columnar(data))


def test_str_input_is_read_like_bytes() -> None:
    assert_good(read_columnar(GOOD_ROWS))
    assert_good(read_columnar(GOOD_ROWS.encode()))


def test_number_forms_are_accepted() -> None:
    samples = read_columnar("-1 +2 .5 5.\n1e-3 2E+2 -3.25e1 0\n")
    # Each cell is a decimal literal; float() of it is the reference, compared exactly.
    np.testing.assert_array_equal(samples.t, [-1.0, 1e-3])
    np.testing.assert_array_equal(samples.position, [[2.0, 0.5, 5.0], [200.0, -32.5, 0.0]])


def test_samples_are_read_only() -> None:
    samples = read_columnar(GOOD_ROWS)
    with pytest.raises(ValueError, match="read-only"):
        samples.t[0] = 5.0


# ----------------------------------------------------------------------------
# rejected cells and rows, with line and column


def test_non_numeric_cell_is_rejected_with_its_line_and_column() -> None:
    error = read_error("# c\n0 1 2 3\n1 2 abc 4\n")
    assert (error.line, error.column) == (3, 3)
    assert error.message == "expected a number, got 'abc'"
    assert str(error) == "expected a number, got 'abc' (line 3, column 3)"


def test_mixed_first_row_is_a_bad_cell_not_a_header() -> None:
    error = read_error("t 1 2 3\n" + GOOD_ROWS)
    assert (error.line, error.column) == (1, 1)
    assert "got 't'" in error.message


def test_words_after_the_first_row_are_not_a_header() -> None:
    error = read_error(GOOD_ROWS + "t x y z\n")
    assert (error.line, error.column) == (4, 1)


def test_too_few_columns_are_rejected_with_the_missing_column() -> None:
    error = read_error("0 1 2 3\n1 2 3\n")
    assert (error.line, error.column) == (2, 4)
    assert error.message.startswith("expected 4 columns (t, x1, x2, x3)")
    assert error.message.endswith("got 3")


def test_too_many_columns_are_rejected_with_the_first_extra_column() -> None:
    error = read_error("0,1,2,3,\n1,2,3,4\n")
    assert (error.line, error.column) == (1, 5)
    assert error.message.endswith("got 5")


def test_a_row_with_another_separator_is_a_column_count_error() -> None:
    # The separator is fixed by the first data row (line 2, whitespace).
    error = read_error("t x y z\n0 1 2 3\n1,2,3,4\n")
    assert (error.line, error.column) == (3, 2)
    assert "separated by whitespace as in the first data row (line 2), got 1" in error.message


def test_empty_cell_is_rejected() -> None:
    error = read_error("0,1,2,3\n1,2,,4\n")
    assert (error.line, error.column) == (2, 3)
    assert error.message == "expected a number, got an empty cell"


def test_decimal_comma_gets_a_hint() -> None:
    error = read_error("0;1,5;2;3\n1;1;1;1\n")
    assert (error.line, error.column) == (1, 2)
    assert "decimal commas are not accepted: write '1.5'" in error.message


@pytest.mark.parametrize("cell", ["nan", "NaN", "inf", "-inf", "Infinity"])
def test_nan_and_inf_cells_are_rejected(cell: str) -> None:
    error = read_error(f"0 1 2 3\n1 2 3 {cell}\n")
    assert (error.line, error.column) == (2, 4)
    assert error.message == f"expected a finite number, got {cell!r}"


def test_overflowing_number_is_rejected() -> None:
    error = read_error("0 1 2 3\n1 1e999 3 4\n")
    assert (error.line, error.column) == (2, 2)
    assert "too large for a float" in error.message


def test_duplicate_time_is_rejected_at_the_second_row() -> None:
    text = "\n".join(f"{t} 0 0 0" for t in ["0", "0.5", "1", "1.5", "1.5", "2"])
    error = read_error("# a\n# b\n" + text)
    assert (error.line, error.column) == (7, 1)
    assert error.message.startswith("time 1.5 at line 7 is not after 1.5 at line 6")
    assert "duplicate" in error.message


def test_decreasing_time_is_rejected_at_the_offending_row() -> None:
    error = read_error("0 0 0 0\n2 0 0 0\n1 0 0 0\n3 0 0 0\n")
    assert (error.line, error.column) == (3, 1)
    assert error.message.startswith("time 1.0 at line 3 is not after 2.0 at line 2")
    assert "decrease" in error.message


# ----------------------------------------------------------------------------
# rejected files


def test_empty_file_is_rejected() -> None:
    for data in ["", b"", "\n\n  \n"]:
        error = read_error(data)
        assert error.line is None
        assert error.message.endswith("got an empty file")


def test_file_of_comments_only_is_rejected() -> None:
    assert read_error("# nothing\n\n# here\n").message.endswith("only blank lines and comments")


def test_header_without_rows_is_rejected() -> None:
    assert read_error("t x y z\n# no data\n").message.endswith("got only a header")


def test_single_row_is_rejected() -> None:
    assert read_error("t x y z\n0 1 2 3\n").message.endswith("got 1")


def test_too_big_input_is_rejected_before_decoding() -> None:
    # Latin-1 bytes past the limit: the size error must come first, not the encoding one.
    data = GOOD_ROWS.encode() + b"\xe9" * 100
    error = read_error(data, max_bytes=50)
    assert error.line is None
    assert error.message == f"the data is {len(data)} bytes; the limit is 50 bytes"


def test_too_many_rows_are_rejected_at_the_first_extra_row() -> None:
    error = read_error("t x y z\n" + GOOD_ROWS, max_rows=2)
    assert error.line == 4
    assert error.message == "expected at most 2 data rows, got more"


def test_nul_byte_is_binary_data() -> None:
    error = read_error(b"0 1 2 3\n1 2\x003 4\n")
    assert error.line == 2
    assert error.message == "expected text, got binary data (a NUL byte at byte offset 11)"


def test_control_byte_garbage_is_binary_data() -> None:
    rng = np.random.default_rng(0)
    garbage = bytes(rng.integers(1, 32, size=400, dtype=np.uint8))
    error = read_error(garbage)
    assert error.message.startswith("expected text, got binary data (")
    assert "of the bytes are control characters" in error.message


def test_latin1_bytes_are_rejected_with_line_and_offset() -> None:
    data = "# donnees\n0 1 2 3\n1 2 3 4 # caf\xe9\n".encode("latin-1")
    error = read_error(data)
    offset = data.index(b"\xe9")
    assert error.line == 3
    assert error.message.startswith(f"expected UTF-8 text, got byte 0xe9 at byte offset {offset}")


def test_byte_offset_counts_the_bom() -> None:
    data = b"\xef\xbb\xbf0 1 2 3\n1 2 3 \xff\n"
    error = read_error(data)
    offset = data.index(b"\xff")
    assert error.line == 2
    assert f"byte offset {offset}" in error.message


# ----------------------------------------------------------------------------
# samples given as arrays


def test_validate_samples_accepts_json_lists() -> None:
    samples = validate_samples(EXPECTED_T.tolist(), EXPECTED_POSITION.tolist())
    assert_good(samples)


def test_validate_samples_names_the_non_finite_entry() -> None:
    position = EXPECTED_POSITION.tolist()
    position[2][1] = float("nan")
    with pytest.raises(DataError, match=r"^position\[2\]\[1\] is nan; expected a finite number$"):
        validate_samples(EXPECTED_T, position)
    with pytest.raises(DataError, match=r"^t\[1\] is inf"):
        validate_samples([0.0, float("inf"), 2.0], EXPECTED_POSITION)


def test_validate_samples_names_the_unordered_time() -> None:
    with pytest.raises(DataError) as info:
        validate_samples([0.0, 1.5, 1.5], EXPECTED_POSITION)
    assert info.value.line is None
    assert info.value.message.startswith("t[2] = 1.5 is not after t[1] = 1.5")


@pytest.mark.parametrize(
    ("t", "position", "match"),
    [
        ([[0.0, 1.0]], [[0, 0, 0]], r"expected t of shape \(N,\), got shape \(1, 2\)"),
        ([0.0, 1.0], [[0, 0], [1, 1]], r"expected position of shape \(N, 3\), got shape \(2, 2\)"),
        (
            [0.0, 1.0, 2.0],
            [[0, 0, 0], [1, 1, 1]],
            "expected as many positions as times, got 2 and 3",
        ),
        ([0.0], [[0, 0, 0]], "expected at least 2 samples, got 1"),
        ([0.0, "a"], [[0, 0, 0], [1, 1, 1]], "expected arrays of numbers"),
    ],
)
def test_validate_samples_rejects_bad_shapes(t: object, position: object, match: str) -> None:
    with pytest.raises(DataError, match=match):
        validate_samples(t, position)


def test_validate_samples_enforces_max_rows() -> None:
    with pytest.raises(DataError, match="expected at most 2 samples, got 3"):
        validate_samples(EXPECTED_T, EXPECTED_POSITION, max_rows=2)


def test_array_samples_errors_carry_the_entry_they_name() -> None:
    position = np.zeros((4, 3))
    position[2, 1] = np.nan
    with pytest.raises(DataError) as bad_cell:
        validate_samples(np.arange(4.0), position)
    assert bad_cell.value.entry == "position[2][1]"
    assert bad_cell.value.line is None
    with pytest.raises(DataError) as bad_time:
        validate_samples(np.array([0.0, 1.0, 1.0, 2.0]), np.zeros((4, 3)))
    assert bad_time.value.entry == "t[2]"
