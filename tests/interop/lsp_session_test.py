"""A third-party client drives `capel lsp`: pytest-lsp (pygls) through one editing
session of open, edit, diagnostics, quick fix, hover, definition, formatting and rename.

Run by `.ci/run` as `pytest tests/interop/lsp_session_test.py`; `CAPEL` names the binary
(default `target/debug/capel`).
"""

import os
import pathlib
import shutil

import pytest
import pytest_lsp
from lsprotocol import types
from pytest_lsp import ClientServerConfig, LanguageClient

ROOT = pathlib.Path(__file__).resolve().parents[2]
CAPEL = os.environ.get("CAPEL", str(ROOT / "target" / "debug" / "capel"))


@pytest_lsp.fixture(config=ClientServerConfig(server_command=[CAPEL, "lsp"]))
async def client(lsp_client: LanguageClient):
    await lsp_client.initialize_session(
        types.InitializeParams(capabilities=types.ClientCapabilities())
    )
    yield
    await lsp_client.shutdown_session()


def position(text: str, needle: str, offset: int = 0) -> types.Position:
    """The LSP position of `needle` in `text` (ASCII text: columns are characters)."""
    at = text.index(needle) + offset
    line = text.count("\n", 0, at)
    return types.Position(line=line, character=at - (text.rfind("\n", 0, at) + 1))


async def settled(client: LanguageClient, uri: str):
    """The diagnostics of `uri` for every edit sent so far: the server publishes them
    before it answers a request."""
    await client.text_document_document_symbol_async(
        types.DocumentSymbolParams(text_document=types.TextDocumentIdentifier(uri=uri))
    )
    return list(client.diagnostics.get(uri, []))


@pytest.mark.asyncio
async def test_an_editing_session(client: LanguageClient, tmp_path: pathlib.Path):
    shutil.copy(ROOT / "domains/furniture/domain.capel", tmp_path / "domain.capel")
    scenario = (ROOT / "domains/furniture/box-handle.scenario").read_text()
    # The copy names the shipped URDF and model files by absolute paths.
    scenario = scenario.replace("../../", f"{ROOT}/").replace(
        '"snapshots/', f'"{ROOT}/domains/furniture/snapshots/'
    )
    path = tmp_path / "box-handle.scenario"
    path.write_text(scenario)
    uri = path.as_uri()
    domain_uri = (tmp_path / "domain.capel").as_uri()

    # Open: a clean file has no diagnostics.
    client.text_document_did_open(
        types.DidOpenTextDocumentParams(
            text_document=types.TextDocumentItem(
                uri=uri, language_id="capel", version=1, text=scenario
            )
        )
    )
    assert await settled(client, uri) == []

    # Edit: a misspelled predicate is reported with capel's code and help.
    start = position(scenario, "(jointOpen o2)) :max", 1)
    end = types.Position(line=start.line, character=start.character + len("jointOpen"))
    client.text_document_did_change(
        types.DidChangeTextDocumentParams(
            text_document=types.VersionedTextDocumentIdentifier(uri=uri, version=2),
            content_changes=[
                types.TextDocumentContentChangePartial(
                    range=types.Range(start=start, end=end), text="jointOpn"
                )
            ],
        )
    )
    diagnostics = await settled(client, uri)
    assert [d.code for d in diagnostics] == ["capel::check::undeclared"]
    assert diagnostics[0].range.start == start
    assert "did you mean `jointOpen`?" in diagnostics[0].message

    # The quick fix puts the nearest name back.
    actions = await client.text_document_code_action_async(
        types.CodeActionParams(
            text_document=types.TextDocumentIdentifier(uri=uri),
            range=types.Range(start=start, end=start),
            context=types.CodeActionContext(diagnostics=diagnostics),
        )
    )
    assert [a.title for a in actions] == ["Replace `jointOpn` with `jointOpen`"]
    edit = actions[0].edit.document_changes[0].edits[0]
    assert edit.new_text == "jointOpen"
    client.text_document_did_change(
        types.DidChangeTextDocumentParams(
            text_document=types.VersionedTextDocumentIdentifier(uri=uri, version=3),
            content_changes=[
                types.TextDocumentContentChangePartial(range=edit.range, text=edit.new_text)
            ],
        )
    )
    assert await settled(client, uri) == []

    # Hover on an object: its joint's limits, read from the URDF.
    hover = await client.text_document_hover_async(
        types.HoverParams(
            text_document=types.TextDocumentIdentifier(uri=uri),
            position=position(scenario, ":object o3", 9),
        )
    )
    assert "joint `handle_joint` (revolute, limits [-0.8, 0]" in hover.contents.value

    # Definition: a predicate goes to the domain file.
    location = await client.text_document_definition_async(
        types.DefinitionParams(
            text_document=types.TextDocumentIdentifier(uri=uri),
            position=position(scenario, "(blocked o2)", 2),
        )
    )
    domain_text = (tmp_path / "domain.capel").read_text()
    assert location.uri == domain_uri
    assert location.range.start == position(domain_text, "blocked ?o")

    # Formatting: the canonical form, and a refusal for a syntax error.
    messy = domain_text.replace("(:types frame", "(:types     frame")
    client.text_document_did_open(
        types.DidOpenTextDocumentParams(
            text_document=types.TextDocumentItem(
                uri=domain_uri, language_id="capel", version=1, text=messy
            )
        )
    )
    edits = await client.text_document_formatting_async(
        types.DocumentFormattingParams(
            text_document=types.TextDocumentIdentifier(uri=domain_uri),
            options=types.FormattingOptions(tab_size=2, insert_spaces=True),
        )
    )
    assert len(edits) == 1 and edits[0].new_text == domain_text
    client.text_document_did_change(
        types.DidChangeTextDocumentParams(
            text_document=types.VersionedTextDocumentIdentifier(uri=domain_uri, version=2),
            content_changes=[types.TextDocumentContentChangeWholeDocument(text=domain_text + "(")],
        )
    )
    with pytest.raises(Exception, match="cannot format a file with 1 syntax error"):
        await client.text_document_formatting_async(
            types.DocumentFormattingParams(
                text_document=types.TextDocumentIdentifier(uri=domain_uri),
                options=types.FormattingOptions(tab_size=2, insert_spaces=True),
            )
        )
    client.text_document_did_change(
        types.DidChangeTextDocumentParams(
            text_document=types.VersionedTextDocumentIdentifier(uri=domain_uri, version=3),
            content_changes=[types.TextDocumentContentChangeWholeDocument(text=domain_text)],
        )
    )

    # Rename a predicate: the open domain and the open scenario change together.
    result = await client.text_document_rename_async(
        types.RenameParams(
            text_document=types.TextDocumentIdentifier(uri=uri),
            position=position(scenario, "(blocked o2)", 2),
            new_name="obstructed",
        )
    )
    changed = {c.text_document.uri: len(c.edits) for c in result.document_changes}
    assert changed == {
        domain_uri: 1,
        uri: scenario.count("(blocked "),
    }
